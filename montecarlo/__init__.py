"""Monte Carlo runs of thrust, weight, launch-speed and temperature errors around a fly-out, and
the margin of safety they call for. Depends on ``sim`` (the batch engine) and ``qdomain``."""

from .execute import SchedulerError
from .margin import MarginResult, failure_curve, margin_study, required_margin
from .runner import StudyResult, fly_range, run_study
from .stats import CI_METHOD, wilson_interval
from .study import ErrorModel, Study, draw, nominal_study

__all__ = ["CI_METHOD", "ErrorModel", "MarginResult", "SchedulerError", "Study", "StudyResult", "draw", "failure_curve",
           "fly_range", "margin_study", "nominal_study", "required_margin", "run_study", "wilson_interval"]
