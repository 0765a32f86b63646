import os

from hypothesis import HealthCheck, settings

# No deadline: the first call of a compiled kernel includes numba's compilation, and the
# machines are shared. CI runs a fixed, derandomized profile so a failure reproduces.
settings.register_profile(
    "ci", max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))
