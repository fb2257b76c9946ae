"""Time integration of a reduced housing alone, shared by the correlation tests.

Modal superposition of M q'' + D q' + K q = b f(t) with D diagonal in the modes
(the `HousingDamping` modal ratio), each mode discretised exactly for an input
that is linear between samples (scipy.signal.cont2discrete, first-order hold).
"""

import numpy as np
import scipy.linalg as la
import scipy.signal as sg

OUTPUT = {"displacement": (lambda w2, dw: [[1.0, 0.0]], 0.0),
          "acceleration": (lambda w2, dw: [[-w2, -dw]], 1.0)}


def respond(housing, load, force, rows, fs, output="displacement"):
    """rows @ q (or @ q'') of the housing under the force history ``load * force``.

    Parameters: load (m,) the load pattern on the coordinates, force (n,) its history
    (N), rows (r, m) output rows, fs the sampling rate (Hz). Returns (r, n).
    """
    M, K, D = housing.mass, housing.stiffness, housing.damping_matrix()
    w2, phi = la.eigh(K, M)
    w2 = np.clip(w2, 0.0, None)
    damping = np.diag(phi.T @ D @ phi)     # 2 zeta_i omega_i
    c_of, feed = OUTPUT[output]
    out = np.zeros((len(rows), len(force)))
    for i in range(len(w2)):
        a = np.array([[0.0, 1.0], [-w2[i], -damping[i]]])
        ss = (a, np.array([[0.0], [1.0]]), np.array(c_of(w2[i], damping[i])),
              np.full((1, 1), feed))
        num, den = sg.ss2tf(*sg.cont2discrete(ss, 1 / fs, method="foh")[:4])
        out += np.outer(rows @ phi[:, i], sg.lfilter(num[0], den, (phi[:, i] @ load) * force))
    return out
