"""Validation against Koike & Mikami (2000), sections 3 and 4, and closed-form answers.

Installed from the folder validation/ as the top-level package ``ddaframe_validation``
(not a subpackage of ddaframe, so that the source folder ddaframe/ is the whole of
ddaframe); run with ``ddaframe validate``. Every number is a
:class:`~ddaframe_validation.records.Record` with its reference, the reference's
source, the relative error, and the wall time and steps of the run that produced it.
"""

# The case names of ``ddaframe validate --case`` (kept here, free of imports, so that the
# command line can check and list them without loading the validation code; it reads
# them only when ``ddaframe validate`` runs or shows its help, not to build its parser).
CASE_NAMES = ("wave_1d", "sweep_spring", "sweep_velocity", "sweep_diameter",
              "rockfall_case1", "rockfall_case2", "rockfall_case3", "rockfall_case4")
