"""Closed forms the reports and studies hold the model against (no run needed): Hertz's floating
plate and ISO 19906's global crushing pressure."""
import math

import numpy as np


def plate_rigidity(E, nu, h):
    """Thin-plate flexural rigidity D = E h^3 / (12 (1 - nu^2)) (N m)."""
    return E * h ** 3 / (12 * (1 - nu ** 2))


def hertz_floating_plate(E, nu, h, k, a):
    """Hertz (1884): an infinite thin plate on a Winkler foundation of modulus k (N/m^3). Returns the
    stiffness P / w0 under a point load, 8 sqrt(k D), the stiffness for the load spread uniformly on a
    disc of radius a (the centre deflection as the Hankel integral (P / 2 pi) int 2 J1(xi a) / (xi a)
    xi / (D xi^4 + k) dxi, J1 from its integral form), and the characteristic length (D / k)^(1/4)."""
    D = plate_rigidity(E, nu, h)
    l = (D / k) ** 0.25
    tau = np.linspace(0, np.pi, 2001)
    xi = np.linspace(1e-6, 60 / l, 60001)
    j1 = np.trapz(np.cos(tau[None, :] - (xi * a)[:, None] * np.sin(tau[None, :])), tau, axis=1) / np.pi
    w = np.trapz(2 * j1 / (xi * a) * xi / (D * xi ** 4 + k), xi) / (2 * np.pi)
    return 8 * math.sqrt(k * D), 1 / w, l


ISO_C_R_MPA = {"Baltic": 1.8, "Arctic": 2.8}  # ISO 19906's ice strength coefficient C_R, as we read the standard


def iso19906_global_pressure(h, w, c_r):
    """ISO 19906 (2019) A.8.2.4.3.2, the global crushing pressure on a vertical structure of width w in
    level ice of thickness h (m; h < 1 m): p_G = C_R ((h / h1)^n (w / h)^m + f_AR), h1 = 1 m, m = -0.16,
    n = -0.5 + h / 5, f_AR = exp(-w / (3 h)) sqrt(1 + 5 h / w); in the unit of c_r.  The standard's text
    is not in this project's library: the coefficients are as we read them."""
    n = -0.50 + h / 5.0
    return c_r * ((h / 1.0) ** n * (w / h) ** -0.16 + math.exp(-w / (3 * h)) * math.sqrt(1 + 5 * h / w))
