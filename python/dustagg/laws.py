"""The laws the project compares with, in SI units, for identical monomers of one material:
the tensile-strength law of Tatsuuma et al. 2019 (ApJ 874, 159), the compressive strength of
Kataoka et al. 2013 (A&A 554, A4) in its full and its low-phi form, and the effective sound
speed both papers use. The derived contact constants follow docs/physics.md (the same as
`dustagg info`)."""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Material:
    name: str
    radius_m: float          # r0
    density_kg_m3: float     # rho0
    surface_energy_J_m2: float
    poisson_ratio: float
    youngs_modulus_Pa: float
    rolling_critical_m: float  # xi_crit

    def with_(self, **changes):
        fields = {**self.__dict__, **changes}
        return Material(**fields)

    @property
    def reduced_radius_m(self):          # R = r0/2
        return 0.5 * self.radius_m

    @property
    def pull_off_force_N(self):          # F_c = 3 pi gamma R
        return 3.0 * math.pi * self.surface_energy_J_m2 * self.reduced_radius_m

    @property
    def reduced_youngs_modulus_Pa(self):  # E* = E/(2 (1 - nu^2)) for two monomers alike
        return self.youngs_modulus_Pa / (2.0 * (1.0 - self.poisson_ratio**2))

    @property
    def contact_radius_m(self):          # a0 = (9 pi gamma R^2/E*)^(1/3), the JKR equilibrium
        return (9.0 * math.pi * self.surface_energy_J_m2 * self.reduced_radius_m**2 / self.reduced_youngs_modulus_Pa) ** (1.0 / 3.0)

    @property
    def critical_separation_m(self):     # delta_c = a0^2/(2 6^(1/3) R), where a contact breaks
        return self.contact_radius_m**2 / (2.0 * 6.0 ** (1.0 / 3.0) * self.reduced_radius_m)

    @property
    def breaking_energy_J(self):         # E_break = 1.5426 F_c delta_c, equilibrium to breaking
        return 1.5426 * self.pull_off_force_N * self.critical_separation_m

    @property
    def mass_kg(self):                   # m0 = 4/3 pi r0^3 rho0
        return 4.0 / 3.0 * math.pi * self.radius_m**3 * self.density_kg_m3

    @property
    def breaking_speed_m_s(self):        # v_break = sqrt(2 E_break/m0), the protocols' speed cap's unit
        return math.sqrt(2.0 * self.breaking_energy_J / self.mass_kg)

    def rolling_energy_J(self, convention="paper"):
        """Energy to roll a monomer 90 degrees about its partner. "paper" (the default, as in
        the paper's Eq. 1 and in Kataoka et al. 2013's pressure): 12 pi^2 gamma R xi_crit =
        6 pi^2 gamma r0 xi_crit, which is also what the Wada et al. 2007 rolling spring
        k_r = 4 F_c/R dissipates over 90 degrees (docs/physics.md); "reduced": 6 pi^2 gamma
        R xi_crit, the form Dominik & Tielens 1997 is often quoted in, half of it."""
        factor = {"paper": 12.0, "reduced": 6.0}[convention]
        return factor * math.pi**2 * self.surface_energy_J_m2 * self.reduced_radius_m * self.rolling_critical_m

    def sound_speed_m_s(self, phi, convention="paper"):
        """c_s,eff = sqrt(E_roll/(rho0 r0^3)) phi (Tatsuuma et al. 2019, Eq. 11)."""
        return math.sqrt(self.rolling_energy_J(convention) / (self.density_kg_m3 * self.radius_m**3)) * phi


ICE = Material("ice", 1e-7, 1000.0, 0.1, 0.25, 7e9, 8e-10)
SILICATE = Material("silicate", 6e-7, 2650.0, 0.02, 0.17, 5.4e10, 2e-9)
MATERIALS = {"ice": ICE, "silicate": SILICATE}

# The paper's fit for ice at r0 = 0.1 um: P_max = C F_c/r0^2 phi_init^beta.
PAPER_C, PAPER_BETA = 0.12, 1.8


def tensile_strength(material, phi, C=PAPER_C, beta=PAPER_BETA):
    """P_max = C F_c/r0^2 phi^beta [Pa] (Tatsuuma et al. 2019, Eq. 20)."""
    return C * material.pull_off_force_N / material.radius_m**2 * phi**beta


def prefactor_C(material, P0_Pa):
    """C of a fit P_max = P0 phi^beta for this material: P0 r0^2/F_c."""
    return P0_Pa * material.radius_m**2 / material.pull_off_force_N


def compressive_strength(material, phi, phi_max=0.33, form="full", convention="paper"):
    """Kataoka et al. 2013: P = E_roll/r0^3 (1/phi - 1/phi_max)^-3 ("full"), or its low-phi
    limit E_roll/r0^3 phi^3 ("low_phi", the line Tatsuuma et al. 2019 draw) [Pa]."""
    scale = material.rolling_energy_J(convention) / material.radius_m**3
    if form == "low_phi":
        return scale * phi**3
    if form != "full":
        raise ValueError("form is 'full' or 'low_phi'")
    return scale * (1.0 / phi - 1.0 / phi_max) ** -3 if phi < phi_max else math.inf


def fit_power_law(x, y, sigma_y=None):
    """y = A x^b by least squares in log space (weights 1/(sigma_y/y)^2 if given): returns
    (A, b, sigma_log_A, sigma_b), the errors from the scatter about the line when no sigma is
    given (as dustagg's own fit.json does)."""
    import numpy as np

    lx, ly = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    if len(lx) < 2:
        raise ValueError("a power-law fit needs at least two points")
    w = np.ones_like(lx) if sigma_y is None else (np.asarray(y, float) / np.asarray(sigma_y, float)) ** 2
    W, Wx, Wy = w.sum(), (w * lx).sum(), (w * ly).sum()
    Wxx, Wxy = (w * lx * lx).sum(), (w * lx * ly).sum()
    det = W * Wxx - Wx * Wx
    b = (W * Wxy - Wx * Wy) / det
    a = (Wxx * Wy - Wx * Wxy) / det
    if sigma_y is None:
        dof = max(len(lx) - 2, 1)
        s2 = ((ly - a - b * lx) ** 2).sum() / dof if len(lx) > 2 else 0.0
        sa, sb = math.sqrt(s2 * Wxx / det), math.sqrt(s2 * W / det)
    else:
        sa, sb = math.sqrt(Wxx / det), math.sqrt(W / det)
    return math.exp(a), b, sa, sb
