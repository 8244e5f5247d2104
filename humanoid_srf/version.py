"""The package version (a leaf module: the certificate records it without importing the package)."""

__version__ = "0.1.0"
