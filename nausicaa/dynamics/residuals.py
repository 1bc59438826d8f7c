"""Residual aerodynamic coefficients (thesis eqs. F.17–F.22, Tables F.9–F.12).

Every residual the plant carries — the thesis calibration and any term a later
stage adds by name — is reduced to the same atom, a :class:`ResidualTerm`:

    C_target += value * feature(x) * regime_weight(alpha_cg)

evaluated with the air data at the CG and then scaled to a force or moment by
``qbar S_ref`` (CL, CD, CY), ``qbar S_ref b_ref`` (Cl, Cn) or ``qbar S_ref c_ref``
(Cm), as in eq. F.21. CL and CD act along the lift and drag directions of the
CG airflow in the body x–z plane (eq. F.20).

Vocabulary (names are what params files and effects use):

- targets:  CL, CD, CY, Cl, Cm, Cn
- features: bias, alpha, beta, p_hat, q_hat, r_hat, delta_a, delta_e, delta_r
  (p_hat = p b_ref / 2V, q_hat = q c_ref / 2V, r_hat = r b_ref / 2V, eq. F.17)
- regimes:  all, attached, transition, post_stall, rbf0, rbf1, rbf2

The regime weights come from the CG angle of attack. With
``sigma = smoothstep(|alpha_cg|; blend_start, blend_full)`` (Table F.10: 14° and 18°)
the three regimes are the quadratic Bernstein partition of unity
``W_att = (1 - sigma)^2, W_tr = 2 sigma (1 - sigma), W_post = sigma^2``: smooth,
summing to one, with the transition weight peaking mid-blend. The thesis names the
regimes and the blend angles but not the weight functions; this is our choice.
``rbf<h>`` is ``W_post * exp(-((alpha_cg - alpha_h) / width)^2 / 2)`` (eq. F.22),
gated by the post-stall weight because Table F.10 groups the RBF centres with the
post-stall residual blend.

Following eq. F.21 literally, the attached lateral-directional coefficients of
Table F.11 apply at every angle of attack (regime ``all``), the transition ones are
weighted by W_tr, and the pitch residual of eq. F.19 uses W_att, W_tr and W_post.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

TARGETS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
FEATURES = ("bias", "alpha", "beta", "p_hat", "q_hat", "r_hat", "delta_a", "delta_e", "delta_r")
REGIMES = ("all", "attached", "transition", "post_stall", "rbf0", "rbf1", "rbf2")

Target = Literal["CL", "CD", "CY", "Cl", "Cm", "Cn"]
Feature = Literal["bias", "alpha", "beta", "p_hat", "q_hat", "r_hat", "delta_a", "delta_e", "delta_r"]
Regime = Literal["all", "attached", "transition", "post_stall", "rbf0", "rbf1", "rbf2"]

_FROZEN = ConfigDict(extra="forbid", frozen=True)


class ResidualTerm(BaseModel):
    """One additive coefficient: C_target += value * feature * regime weight."""

    model_config = _FROZEN

    target: Target
    feature: Feature
    regime: Regime = "all"
    value: float

    def codes(self) -> tuple[int, int, int, float]:
        """The numeric row the kernel evaluates: (target, feature, regime, value)."""
        return TARGETS.index(self.target), FEATURES.index(self.feature), REGIMES.index(self.regime), self.value


class LateralDerivatives(BaseModel):
    """Derivative-form coefficients C_0 + C_beta beta + C_p p_hat + C_r r_hat (eq. F.18)."""

    model_config = _FROZEN

    bias: float = 0.0
    beta: float = 0.0
    p_hat: float = 0.0
    r_hat: float = 0.0


class ResidualParams(BaseModel):
    """The calibrated residual model of Tables F.9–F.12 (defaults are the thesis' accepted calibration)."""

    model_config = _FROZEN

    blend_start_deg: float = Field(14.0, ge=0.0, le=90.0, description="post-stall residual blend start (Table F.10)")
    blend_full_deg: float = Field(18.0, ge=0.0, le=90.0, description="post-stall residual blend full (Table F.10)")
    rbf_centres_deg: tuple[float, float, float] = (20.0, 45.0, 70.0)
    rbf_width_deg: float = Field(15.0, gt=0.0)

    # Pitch residual, eq. F.19 and Table F.9.
    cm_bias: float = 0.0
    cm_attached: float = 0.11310
    cm_transition: float = 0.05712
    cm_post_stall: float = 0.07586
    cmq_post_stall: float = 4.0
    # Post-stall lift and drag residuals along the CG lift/drag directions (eq. F.20; zero in Table F.9).
    cl_post_stall: float = 0.0
    cd_post_stall: float = 0.0

    # Lateral-directional residuals, Table F.11.
    side_force_attached: LateralDerivatives = LateralDerivatives(beta=-1.98)
    roll_attached: LateralDerivatives = LateralDerivatives()
    yaw_attached: LateralDerivatives = LateralDerivatives(beta=-0.0343)
    side_force_transition: LateralDerivatives = LateralDerivatives(r_hat=-3.00)
    roll_transition: LateralDerivatives = LateralDerivatives()
    yaw_transition: LateralDerivatives = LateralDerivatives(beta=-0.0147, p_hat=-0.146)

    # Post-stall RBF coefficient vectors at the three centres, Table F.12: "<target>.<feature>" -> (c1, c2, c3).
    rbf: dict[str, tuple[float, float, float]] = Field(
        default_factory=lambda: {"Cl.r_hat": (-0.460, 0.0, 0.0), "Cn.beta": (-0.0187, 0.0, 0.0), "Cn.p_hat": (-0.0712, 0.0, 0.0)}
    )

    @field_validator("rbf")
    @classmethod
    def _known_rbf_keys(cls, value: dict[str, tuple[float, float, float]]) -> dict[str, tuple[float, float, float]]:
        for key in value:
            _split_rbf_key(key)
        return value

    @model_validator(mode="after")
    def _blend_is_ordered(self) -> "ResidualParams":
        if self.blend_full_deg <= self.blend_start_deg:
            raise ValueError(
                f"blend_full_deg ({self.blend_full_deg}) must be greater than blend_start_deg ({self.blend_start_deg})"
            )
        return self

    def terms(self) -> list[ResidualTerm]:
        """The model as a flat list of terms (zero coefficients left out)."""
        rows: list[tuple[str, str, str, float]] = [
            ("Cm", "bias", "all", self.cm_bias),
            ("Cm", "bias", "attached", self.cm_attached),
            ("Cm", "bias", "transition", self.cm_transition),
            ("Cm", "bias", "post_stall", self.cm_post_stall),
            ("Cm", "q_hat", "post_stall", self.cmq_post_stall),
            ("CL", "bias", "post_stall", self.cl_post_stall),
            ("CD", "bias", "post_stall", self.cd_post_stall),
        ]
        lateral = {
            ("CY", "all"): self.side_force_attached,
            ("Cl", "all"): self.roll_attached,
            ("Cn", "all"): self.yaw_attached,
            ("CY", "transition"): self.side_force_transition,
            ("Cl", "transition"): self.roll_transition,
            ("Cn", "transition"): self.yaw_transition,
        }
        for (target, regime), derivatives in lateral.items():
            rows += [(target, feature, regime, value) for feature, value in derivatives.model_dump().items()]
        for key, values in self.rbf.items():
            target, feature = _split_rbf_key(key)
            rows += [(target, feature, f"rbf{h}", value) for h, value in enumerate(values)]
        return [ResidualTerm(target=t, feature=f, regime=r, value=v) for t, f, r, v in rows if v != 0.0]


def _split_rbf_key(key: str) -> tuple[str, str]:
    target, _, feature = key.partition(".")
    if target not in TARGETS or feature not in FEATURES:
        raise ValueError(
            f"rbf key {key!r}: expected '<target>.<feature>' with target in {', '.join(TARGETS)} "
            f"and feature in {', '.join(FEATURES)}"
        )
    return target, feature
