"""ddaframe: Discontinuous Deformation Analysis with elastic circular elements.

Implements Koike & Mikami (2000): discs with four unknowns each (translation u, v,
rotation, uniform strain), a registry of potential-energy terms, block-sparse
assembly and Shi's open-close contact iteration.
"""
from .errors import DdaError, HealthStop, NumericalError, PluginError, SceneError
from .model import ContactReport, Model, StepStats
from .terms import Term, register, registered_terms

__version__ = "0.1.0"

__all__ = ["ContactReport", "DdaError", "HealthStop", "Model", "NumericalError", "PluginError", "SceneError",
           "StepStats", "Term", "__version__", "register", "registered_terms"]
