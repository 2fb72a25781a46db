r"""Tangential contact law with history (Cundall & Strack 1979) and a Coulomb cap.

A ddaframe plugin: it uses only the public API (``ddaframe.terms``) and is found through
the entry-point group ``ddaframe.terms`` once installed (``pip install plugins/cundall_strack``),
or by listing this file under ``plugins:`` in a scene. The spring with history is
``ddaframe.terms.HistoryShearLaw`` (docs/formulation.md); this law gives it a constant
stiffness ks, the scene's ``contact.shear.stiffness`` (default the normal stiffness).
"""
from ddaframe.terms import HistoryShearLaw, register


@register
class CundallStrack(HistoryShearLaw):
    r"""Tangential spring of constant ks on the shear displacement accumulated since the
    contact closed.

    Stick: Pi = ks/2 (s0 + ds)^2, K_ab = ks G_a^T G_b, F_a = -ks s0 G_a^T.
    Slip (|ks (s0 + ds)| > mu fn): Pi = s mu fn0 ds, F_a = -s mu fn0 G_a^T, K = 0;
    on commit s0 = s mu fn / ks (Coulomb cap). s0 = 0 when the contact opens.
    """

    name = "cundall_strack"
    #: the history law's energy-consistent form holds: ks is constant (docs/formulation.md §5.8)
    conserving = True
    paper_equation = "replaces 31-33 (stick spring with history)"
