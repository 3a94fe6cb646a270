"""JWL detonation-product equation of state and the CJ / Taylor-wave analysis (physics.md 2-3).

All in SI units; V = rho0/rho is the relative volume, E0 the chemical energy per unit initial
volume (J/m^3). Pure numpy (no scipy).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _golden_min(fun, a, b, tol=1e-13, maxit=300):
    """Minimise a unimodal scalar function on [a, b] by golden-section search."""
    g = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fun(c), fun(d)
    for _ in range(maxit):
        if abs(b - a) < tol * max(1.0, abs(a) + abs(b)):
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = fun(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = fun(d)
    return 0.5 * (a + b)


@dataclass
class JWL:
    rho0: float
    A: float
    B: float
    R1: float
    R2: float
    omega: float
    E0: float
    name: str = "JWL"

    @classmethod
    def from_table(cls, t):
        """From a material table (data file dict): keys rho0, A, B, R1, R2, omega (or w), E0."""
        return cls(rho0=float(t["rho0"]), A=float(t["A"]), B=float(t["B"]), R1=float(t["R1"]),
                   R2=float(t["R2"]), omega=float(t.get("omega", t.get("w"))), E0=float(t["E0"]),
                   name=str(t.get("name", "JWL")))

    # ---- equation of state ----------------------------------------------------------------
    def pressure(self, rho, e):
        """Product pressure p(rho, e), e the specific internal energy (J/kg), Eq. 3."""
        th = np.asarray(rho, float) / self.rho0
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            return (self.A * (1 - self.omega * th / self.R1) * np.exp(-self.R1 / th)
                    + self.B * (1 - self.omega * th / self.R2) * np.exp(-self.R2 / th)
                    + self.omega * np.asarray(rho, float) * e)

    def _f(self, V):
        A, B, R1, R2, w = self.A, self.B, self.R1, self.R2, self.omega
        return A * (1 - w / (R1 * V)) * np.exp(-R1 * V) + B * (1 - w / (R2 * V)) * np.exp(-R2 * V)

    def hugoniot(self, V):
        """Product Hugoniot from (V = 1, p = 0, e0): p_H(V) = [f(V) + w E0/V] / [1 - w(1-V)/(2V)]."""
        V = np.asarray(V, float)
        w = self.omega
        return (self._f(V) + w * self.E0 / V) / (1 - w * (1 - V) / (2 * V))

    def rayleigh(self, V, D):
        """Rayleigh line through (V = 1, p = 0): p = rho0 D^2 (1 - V)."""
        return self.rho0 * D ** 2 * (1 - np.asarray(V, float))

    # ---- CJ state ---------------------------------------------------------------------------
    def cj(self):
        """CJ state from the tangency of the Rayleigh line with the product Hugoniot.

        Minimises D^2 = p_H(V) / (rho0 (1 - V)) over V in (V_min, 1) where the Hugoniot
        denominator is positive. Returns dict V, rho, p, D, u, c.
        """
        w = self.omega
        vmin = w / (2 + w) + 1e-9          # 1 - w(1-V)/(2V) > 0  <=>  V > w/(2+w)
        d2 = lambda V: self.hugoniot(V) / (self.rho0 * (1 - V))
        # bracket on a grid, then refine
        grid = np.linspace(vmin + 1e-6, 1 - 1e-6, 20001)
        vals = d2(grid)
        vals = np.where(np.isfinite(vals) & (vals > 0), vals, np.inf)
        i = int(np.argmin(vals))
        a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        V = _golden_min(d2, a, b)
        D = float(np.sqrt(d2(V)))
        p = float(self.hugoniot(V))
        u = D * (1 - V)
        # sound speed on the isentrope through CJ equals D - u at the CJ point
        return {"V": V, "rho": self.rho0 / V, "p": p, "D": D, "u": u, "c": D - u}

    # ---- isentrope through CJ and Taylor wave ------------------------------------------------
    def _isentrope_C(self, cj):
        V = cj["V"]
        return (cj["p"] - self.A * np.exp(-self.R1 * V) - self.B * np.exp(-self.R2 * V)) * V ** (1 + self.omega)

    def isentrope(self, V, cj=None):
        """p_s(V) = A e^(-R1 V) + B e^(-R2 V) + C V^(-(1+w)), C from p_s(V_CJ) = P_CJ."""
        cj = cj or self.cj()
        C = self._isentrope_C(cj)
        V = np.asarray(V, float)
        return self.A * np.exp(-self.R1 * V) + self.B * np.exp(-self.R2 * V) + C * V ** (-(1 + self.omega))

    def isentrope_c(self, V, cj=None):
        cj = cj or self.cj()
        C = self._isentrope_C(cj)
        V = np.asarray(V, float)
        w = self.omega
        c2 = V ** 2 / self.rho0 * (self.A * self.R1 * np.exp(-self.R1 * V) + self.B * self.R2 * np.exp(-self.R2 * V)
                                   + C * (1 + w) * V ** (-(2 + w)))
        return np.sqrt(c2)

    def taylor_table(self, cj=None, vmax=1e4, n=20000):
        """Tabulate the centred simple wave behind the CJ front.

        Returns dict of arrays V, p, u, c, xi (= x/t = u + c), ordered from the CJ point outwards
        (decreasing xi). u(V) = u_CJ - int_{V_CJ}^{V} c/V' dV'.
        """
        cj = cj or self.cj()
        s = np.linspace(np.log(cj["V"]), np.log(vmax), n)   # integrate in ln V: du = -c dlnV
        V = np.exp(s)
        c = self.isentrope_c(V, cj)
        u = cj["u"] - np.concatenate([[0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * np.diff(s))])
        return {"V": V, "p": self.isentrope(V, cj), "u": u, "c": c, "xi": u + c}

    def taylor_wave(self, x, t, end="free_surface", cj=None):
        """Exact CJ detonation + Taylor wave at positions x (m) and time t (s), initiation at x = 0.

        end: "free_surface" (fan continues into vacuum) or "rigid_wall" (fan stops at u = 0).
        Returns dict x, rho, p, v (unburnt explosive at rest ahead of x = D t).
        """
        cj = cj or self.cj()
        tab = self.taylor_table(cj)
        xi = np.asarray(x, float) / t
        if end == "rigid_wall":
            k = np.argmax(tab["u"] <= 0)
            for key in tab:
                tab[key] = tab[key][: k + 1]
        # interpolate in xi (tab xi decreasing -> reverse)
        rx = tab["xi"][::-1]
        V = np.interp(xi, rx, tab["V"][::-1])
        p = np.interp(xi, rx, tab["p"][::-1])
        u = np.interp(xi, rx, tab["u"][::-1])
        rho = self.rho0 / V
        if end == "free_surface":
            vac = xi < rx[0]
            rho[vac], p[vac], u[vac] = 0.0, 0.0, np.nan
        ahead = xi > cj["D"]
        rho[ahead], p[ahead], u[ahead] = self.rho0, 0.0, 0.0
        return {"x": np.asarray(x, float), "rho": rho, "p": p, "v": u}

    def escape_velocity(self, cj=None, vmax=1e6):
        """u_CJ - int_{V_CJ}^{inf} c/V dV (free-surface fan edge), with the analytic
        large-V tail c ~ k V^(-w/2) added beyond vmax."""
        cj = cj or self.cj()
        tab = self.taylor_table(cj, vmax=vmax, n=200000)
        k = tab["c"][-1] * vmax ** (self.omega / 2)
        return float(tab["u"][-1] - k * (2 / self.omega) * vmax ** (-self.omega / 2))
