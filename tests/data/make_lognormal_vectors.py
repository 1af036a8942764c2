"""Generate tests/data/lognormal_noise_vectors.csv: the log-normal OU noise step, written out independently.

Definition (docs/noise.md): sigma^2 = ln(1 + cv^2); a = exp(-dt/tau); Y_next = a*Y_prev + sqrt(1 - a^2)*Z;
X = exp(sigma*Y_next - sigma^2/2). tau = 0 means a = 0; tau = inf means a = 1.

Computed in 50-digit decimal arithmetic (no numpy, nothing from resusfoam), printed with 17 significant digits.
Columns: cv,tau,dt,y_prev,z,a,y_next,x  (tau in s; 'inf' for an infinite correlation time).
Run:  python tests/data/make_lognormal_vectors.py > tests/data/lognormal_noise_vectors.csv
"""
from decimal import Decimal, getcontext

getcontext().prec = 50

CASES = [
    # cv, tau [s], dt [s], y_prev, z
    ("0.2", "0.01", "0.001", "0.0", "0.0"),
    ("0.2", "0.01", "0.001", "1.0", "0.0"),
    ("0.2", "0.01", "0.001", "0.0", "1.0"),
    ("0.2", "0.01", "0.001", "-1.3", "0.7"),
    ("0.4", "0.005", "0.001", "0.5", "-0.25"),
    ("0.4", "0.005", "0.005", "2.0", "-1.5"),
    ("0.4", "0.005", "0.05", "3.0", "0.1"),
    ("0.38", "0.0123", "0.0000001", "-0.3", "2.5"),
    ("0.38", "1e-6", "0.001", "1.7", "-0.4"),
    ("1.0", "0.02", "0.004", "-2.2", "1.1"),
    ("2.5", "0.1", "0.01", "0.9", "-3.0"),
    ("0.0", "0.01", "0.001", "1.2", "0.3"),
    ("0.2", "0", "0.001", "1.2", "0.3"),
    ("0.2", "inf", "0.001", "1.2", "0.3"),
    ("0.36", "0.0008", "0.0002", "-4.0", "4.0"),
    ("0.05", "3.0", "0.5", "0.25", "0.75"),
]


def row(cv: str, tau: str, dt: str, y_prev: str, z: str) -> list[Decimal]:
    c, d, y0, zz = Decimal(cv), Decimal(dt), Decimal(y_prev), Decimal(z)
    if tau == "inf":
        a = Decimal(1)
    elif Decimal(tau) == 0:
        a = Decimal(0)
    else:
        a = (-d / Decimal(tau)).exp()
    y1 = a * y0 + (1 - a * a).sqrt() * zz
    s2 = (1 + c * c).ln()
    x = (s2.sqrt() * y1 - s2 / 2).exp()
    return [a, y1, x]


def main() -> None:
    print("cv,tau,dt,y_prev,z,a,y_next,x")
    for case in CASES:
        out = row(*case)
        print(",".join(list(case) + [f"{float(v):.17g}" for v in out]))


if __name__ == "__main__":
    main()
