"""Validation against Koike & Mikami (2000), sections 3 and 4, and closed-form answers.

Installed as ``ddaframe.validation``; run with ``ddaframe validate``. Every number is a
:class:`~ddaframe.validation.records.Record` with its reference, the reference's
source, the relative error, and the wall time and steps of the run that produced it.
"""
