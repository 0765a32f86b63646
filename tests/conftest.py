import os

from hypothesis import HealthCheck, settings

# No deadline: the first call of a compiled kernel includes numba's compilation, and the
# machines are shared. The default profile is fixed and derandomized, so every run (CI's and a
# user's) checks the same examples and a failure reproduces; HYPOTHESIS_PROFILE=dev explores
# new random examples.
settings.register_profile(
    "ci", max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
