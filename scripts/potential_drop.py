"""The reference for the oscillating square droplet (cases.md, case 1) at its
amplitude: an inviscid two-dimensional drop in a void, in potential flow,
driven by surface tension alone, solved by a boundary integral method.

Lamb's T₄ is the period of an infinitesimal mode 4. The square's mode is
not small (its ε₄ starts at −0.157), and a large inviscid mode oscillates
more slowly; this computes how much, with nothing of the solver in it.

The method (Baker, Meiron & Orszag, J. Fluid Mech. 123, 1982; the
equal-arclength frame of Hou, Lowengrub & Shelley, J. Comput. Phys. 114,
1994): the interface z(α) (complex, counter-clockwise, α ∈ [0, 2π), N
points equally spaced in arclength) carries the velocity potential φ. The
complex potential inside is a Cauchy integral of a real density μ,

    w(z) = (1/2πi) ∮ μ(ζ) dζ / (ζ − z),

whose limit on the curve from inside is μ(z) + (1/2πi) ∮ (μ(ζ) − μ(z)) dζ /
(ζ − z): a smooth integrand, so the trapezoid rule is spectrally accurate
(its diagonal term is μ_α). Re w = φ gives μ; Im w = ψ, the stream function,
and the velocity is u + iv = z_α (φ_α − iψ_α) / |z_α|². The points move with
the normal velocity and a tangential one that keeps them equally spaced in
arclength; Bernoulli's equation with the pressure σκ inside the interface
(zero outside) moves φ along them:

    Dφ/Dt = −½|u|² − σκ/ρ + V·u,   V the points' velocity.

Time: classical Runge–Kutta; a high-order Fourier filter on z and φ each
step (exp(−36 (|k|/k_max)^36)) against aliasing. The square's corners are
rounded as a superellipse |x|^p + |y|^p = (a/2)^p (analytic, so spectral
convergence holds); the period converges as p grows (validate's table:
the corners' effect halves as p doubles).
"""
import numpy as np

# cases.md, case 1: ethanol.
SIGMA = 0.02361
RHO = 797.88


def wavenumbers(n):
    k = np.fft.fftfreq(n, 1.0 / n)
    k[n // 2] = 0.0  # the Nyquist mode has no derivative on a real grid
    return k


def derivative(f):
    """∂f/∂α of periodic samples (real or complex)."""
    k = wavenumbers(len(f))
    d = np.fft.ifft(1j * k * np.fft.fft(f))
    return d if np.iscomplexobj(f) else d.real


def antiderivative(f):
    """The periodic antiderivative of zero-mean samples, 0 at α = 0."""
    n = len(f)
    k = wavenumbers(n)
    spectrum = np.fft.fft(f)
    spectrum[0] = 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(k != 0, spectrum / (1j * k), 0.0)
    result = np.fft.ifft(g).real
    return result - result[0]


def filtered(f):
    n = len(f)
    k = np.abs(wavenumbers(n)) / (n // 2)
    d = np.fft.ifft(np.exp(-36.0 * k ** 36) * np.fft.fft(f))
    return d if np.iscomplexobj(f) else d.real


def differentiation_matrix(n):
    """The spectral ∂/∂α on n equispaced periodic points (n even)."""
    h = 2 * np.pi / n
    i = np.arange(n)
    d = (i[:, None] - i[None, :]) % n
    with np.errstate(divide="ignore"):
        m = 0.5 * (-1.0) ** d / np.tan(d * h / 2)
    m[d == 0] = 0.0
    return m


def boundary_velocity(z, phi, dmat=None):
    """The velocity (complex u + iv) at the interface points of the harmonic
    φ inside the curve z with the boundary values `phi`, and ψ."""
    n = len(z)
    h = 2 * np.pi / n
    if dmat is None:
        dmat = differentiation_matrix(n)
    za = derivative(z)
    dz = z[None, :] - z[:, None]  # ζ_j − z_k, row k
    np.fill_diagonal(dz, 1.0)
    c = (h / (2j * np.pi)) * za[None, :] / dz
    np.fill_diagonal(c, 0.0)
    # w_k = μ_k + Σ_j c_kj (μ_j − μ_k) + (h/2πi) (∂μ/∂α)_k
    w = np.eye(n) + c - np.diag(c.sum(axis=1)) + (h / (2j * np.pi)) * dmat
    mu = np.linalg.solve(w.real, phi)
    psi = (w @ mu).imag
    velocity = za * (derivative(phi) - 1j * derivative(psi)) / np.abs(za) ** 2
    return velocity, psi


def curvature(z):
    za, zaa = derivative(z), derivative(derivative(z))
    return (np.conj(za) * zaa).imag / np.abs(za) ** 3


def rates(z, phi, sigma, rho, dmat):
    """dz/dt and dφ/dt of the equally spaced points."""
    u, _ = boundary_velocity(z, phi, dmat)
    za = derivative(z)
    s_alpha = np.abs(za)
    tangent = za / s_alpha
    normal = -1j * tangent  # outward
    un = (u * np.conj(normal)).real
    kappa = curvature(z)
    theta_alpha = kappa * s_alpha
    # Equal arclength: ∂s_α/∂t = T_α + θ_α U_n the same at every α.
    source = theta_alpha * un
    t_speed = antiderivative(source.mean() - source)
    v = un * normal + t_speed * tangent
    dphi = -0.5 * np.abs(u) ** 2 - sigma * kappa / rho + (v * np.conj(u)).real
    return v, dphi


def equal_arclength(curve, n, fine=20000):
    """n points equally spaced in arclength on the closed curve given as a
    function of a parameter t ∈ [0, 2π), counter-clockwise."""
    t = np.linspace(0.0, 2 * np.pi, fine, endpoint=False)
    zf = curve(t)
    seg = np.abs(np.diff(np.append(zf, zf[0])))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.linspace(0.0, s[-1], n, endpoint=False)
    tt = np.interp(targets, s, np.append(t, 2 * np.pi))
    return curve(tt)


def superellipse(side, p):
    """|x|^p + |y|^p = (side/2)^p in polar form (p even: analytic), as a
    function of the polar angle: the square of that side as p grows, its
    corners rounded over about side/p."""
    def curve(t):
        r = side / 2 * (np.abs(np.cos(t)) ** p + np.abs(np.sin(t)) ** p) ** (-1.0 / p)
        return r * np.exp(1j * t)
    return curve


def mode_curve(radius, n_mode, epsilon):
    def curve(t):
        return radius * (1 + epsilon * np.cos(n_mode * t)) * np.exp(1j * t)
    return curve


def area(z):
    """(1/2i) ∮ z̄ dz."""
    return (np.conj(z) * derivative(z)).imag.mean() * np.pi


def mode4_amplitude(z):
    """ε₄ as the unit reads it (observables' contour.mode4_amplitude): the
    area integral of Re z⁴ over π R⁶, R² = A/π, about the origin (the drop's
    centroid by symmetry)."""
    moment = (z ** 4 * np.conj(z) * derivative(z)).imag.mean() * np.pi  # Re ∫ z⁴ dA
    r2 = area(z) / np.pi
    return moment / (np.pi * r2 ** 3)


def lamb_period(radius, n_mode=4, sigma=SIGMA, rho=RHO):
    """The linear period of mode n of an inviscid 2D drop in a void (ρ the
    sum of both fluids' for a drop in another fluid)."""
    return 2 * np.pi / np.sqrt(n_mode * (n_mode ** 2 - 1) * sigma / (rho * radius ** 3))


def decay_rate(radius, n_mode, sigma, rho, mu):
    """The linear viscous decay rate of mode n of a 2D drop, 1/s, for the
    amplitude (∝ e^{−γt}): `rho` and `mu` are (inside, outside).

    Two parts (Lamb's dissipation method: γ = ⟨D⟩ / 2E, ⟨D⟩ the mean rate
    of dissipation over a cycle, E the cycle's energy):
    - the irrotational flows φ = A rⁿ cos nφ inside and A R²ⁿ r⁻ⁿ cos nφ
      outside dissipate 2μ∫e:e = μ∮∂|u|²/∂n, which gives
      γ₀ = n [2(n − 1) μ_in + 2(n + 1) μ_out] / [R² (ρ_in + ρ_out)]
      (2n(n − 1)ν/R² for a drop in a void);
    - their tangential velocities at r = R are opposite, 2nAR^{n−1} sin nφ
      apart; an oscillating shear layer on each side carries that jump,
      shared so that the stresses match (each side's μ/δ = √(μρω/2)), and
      dissipates γ₁ = 2n √(ω/2) s / [R (ρ_in + ρ_out)] with
      s = s_in s_out / (s_in + s_out), s = √(μρ), ω Lamb's frequency.
    Returns (γ₀, γ₁)."""
    (rho_in, rho_out), (mu_in, mu_out) = rho, mu
    mass = radius ** 2 * (rho_in + rho_out)
    irrotational = n_mode * (2 * (n_mode - 1) * mu_in + 2 * (n_mode + 1) * mu_out) / mass
    omega = 2 * np.pi / lamb_period(radius, n_mode, sigma, rho_in + rho_out)
    s_in, s_out = np.sqrt(mu_in * rho_in), np.sqrt(mu_out * rho_out)
    shared = s_in * s_out / (s_in + s_out) if s_in + s_out > 0 else 0.0
    layer = 2 * n_mode * np.sqrt(omega / 2) * shared / (radius * (rho_in + rho_out))
    return irrotational, layer


def lamb_period_of_area(area, n_mode=4, sigma=SIGMA, rho=RHO):
    """`lamb_period` of the drop of that area's radius."""
    return lamb_period(np.sqrt(area / np.pi), n_mode, sigma, rho)


def oscillate(curve, n, stop, dt, sigma=SIGMA, rho=RHO, every=1):
    """Runs the drop from rest from the closed curve; returns times, the
    mode-4 amplitude, the area and the final points."""
    z = equal_arclength(curve, n)
    phi = np.zeros(n)
    dmat = differentiation_matrix(n)
    times, eps, areas = [0.0], [mode4_amplitude(z)], [area(z)]
    steps = int(round(stop / dt))
    for step in range(1, steps + 1):
        k1 = rates(z, phi, sigma, rho, dmat)
        k2 = rates(z + 0.5 * dt * k1[0], phi + 0.5 * dt * k1[1], sigma, rho, dmat)
        k3 = rates(z + 0.5 * dt * k2[0], phi + 0.5 * dt * k2[1], sigma, rho, dmat)
        k4 = rates(z + dt * k3[0], phi + dt * k3[1], sigma, rho, dmat)
        z = filtered(z + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]))
        phi = filtered(phi + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))
        if not (np.all(np.isfinite(z)) and np.all(np.isfinite(phi))):
            raise FloatingPointError(f"the drop blew up at t = {step * dt:.4f} s")
        if step % every == 0:
            times.append(step * dt)
            eps.append(mode4_amplitude(z))
            areas.append(area(z))
    return np.array(times), np.array(eps), np.array(areas), z
