"""Campaigns: many walks of the closed loop (:mod:`humanoid_srf.walking`) under conditions nobody tuned
for, run through the generic executor (:mod:`humanoid_srf.executor`).

* :mod:`.pushes` -- the push campaign: for each direction and phase of the step cycle, the largest
  impulse on the pelvis after which the robot keeps walking (``humanoid-srf pushes``).
"""
