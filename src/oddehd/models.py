"""From parameter mappings (one config section) to the data behind a figure.

These functions assemble the physics modules; they do no I/O, so that users
can call them on their own waveforms.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .elasticity import modulus_on_circles
from .hydrodynamics import Filament
from .normal_form import NormalForm, integrate_normal_form
from .centreline import (
    best_projection_angle,
    dresdner_katz,
    project_to_plane,
    relative_angles,
    sigma_from_tangent,
)
from .shape_basis import pca_basis, phase_frequency, project, scale_to_mean_orbit
from .swimming import CircleGait, rotate, swim


def build_normal_form(elasticity):
    """:class:`NormalForm` from a mapping with ``ke, ko, kn`` and optional ``kno, kd``."""
    return NormalForm(
        ke=float(elasticity["ke"]),
        ko=float(elasticity["ko"]),
        kn=float(elasticity["kn"]),
        kno=float(elasticity.get("kno", 0.0)),
        kd=float(elasticity.get("kd", 0.0)),
    )


def build_filament(filament, elasticity):
    """:class:`Filament` in the paper's units (``xi_perp = Sp**4 |ke| / |ko|``).

    ``filament`` holds ``n_links``, ``sperm_number`` and ``drag_ratio``.
    """
    return Filament(
        n_links=int(filament["n_links"]),
        sperm_number=float(filament["sperm_number"]),
        drag_ratio=float(filament["drag_ratio"]),
        ke_over_ko=abs(float(elasticity["ke"]) / float(elasticity["ko"])),
    )


def nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat):
    """Symmetric grid of ``nu_hat`` (radians per length), ``n_nu_hat`` points."""
    return 2.0 * np.pi * np.linspace(-nu_hat_max_over_2pi, nu_hat_max_over_2pi, n_nu_hat)


def data_waveform(data, n_links, smoothing_degree=None, plane_angle=None):
    """Relative angles of a waveform read by :func:`oddehd.loaders.load_waveform`.

    Parameters
    ----------
    data : xarray.Dataset
        Centreline ``x, y[, z]`` on (``time``, ``point``) or ``tangent_angle``
        on (``time``, ``s``).
    n_links : int
    smoothing_degree : int, optional
        Degree of the Legendre fit of the tangent angle along s (None: none).
    plane_angle : float, optional
        For 3-D centrelines, the projection plane's direction in (y, z), in
        degrees; ``None`` picks the plane in which the beat is most
        two-dimensional (:func:`oddehd.centreline.best_projection_angle`).

    Returns
    -------
    xarray.Dataset
        ``sigma`` on (``time``, ``s``), with the choices made as attributes.
    """
    time = data.time.values
    attrs = {"smoothing_degree": -1 if smoothing_degree is None else int(smoothing_degree)}
    if "tangent_angle" in data:
        psi = data.tangent_angle.transpose("time", "s").values
        s = np.broadcast_to(data.s.values, psi.shape)
        sigma = sigma_from_tangent(psi, s, n_links, time, smoothing_degree)
    else:
        x, y = data.x.transpose("time", "point").values, data.y.transpose("time", "point").values
        if "z" in data:
            z = data.z.transpose("time", "point").values
            if plane_angle is None:
                angle, _ = best_projection_angle(x, y, z, n_links, time, smoothing_degree)
            else:
                angle = np.radians(plane_angle)
            x, y = project_to_plane(x, y, z, angle)
            attrs["projection_angle_deg"] = float(np.degrees(angle))
        sigma = relative_angles(x, y, n_links, time, smoothing_degree)
    sigma = sigma.assign_coords(time=sigma.time.assign_attrs(data.time.attrs))
    ds = sigma.to_dataset()
    ds.attrs = attrs
    return ds


def dresdner_katz_waveform(n_links, a, b, k, n_frames, n_points):
    """Relative angles of the Dresdner-Katz human sperm waveform over one period."""
    x, y, t = dresdner_katz(a, b, k, n_frames, n_points)
    return relative_angles(x, y, n_links, t).to_dataset()


def basis_dataset(waveform, scale_to_data_orbit=False):
    """PCA basis of ``waveform.sigma``, the data's coordinates ``q`` and diagnostics.

    With ``scale_to_data_orbit`` the first two modes are scaled so that the
    data's mean orbit is the unit circle (then ``W`` is not orthonormal).
    Attributes: ``variance_two_modes``, ``phase_frequency`` (cycles per unit
    of the waveform's time), ``mean_orbit_radius`` (unscaled basis).
    """
    basis = pca_basis(waveform.sigma)
    q = project(waveform.sigma, basis)
    radius = float(np.mean(np.hypot(q.sel(mode=1), q.sel(mode=2))))
    if scale_to_data_orbit:
        basis, radius = scale_to_mean_orbit(basis, q)
        q = project(waveform.sigma, basis)
    basis["q"] = q
    basis.attrs = {
        "variance_two_modes": float(basis.explained_variance[:2].sum()),
        "phase_frequency": phase_frequency(q),
        "phase_frequency_units": "cycles per " + waveform.time.attrs.get("units", "1"),
        "mean_orbit_radius": radius,
        "scaled_to_data_orbit": int(bool(scale_to_data_orbit)),
    } | {f"waveform_{k}": v for k, v in waveform.attrs.items() if k != "parameters"}
    return basis


def modulus_dataset(basis, filament, clamped, elasticity, modulus, progress=None):
    """Odd-bending modulus on the configured circles for one model.

    Parameters
    ----------
    basis : xarray.Dataset
        Shape basis (:func:`oddehd.shape_basis.pca_basis`).
    filament : mapping
        ``n_links, sperm_number, drag_ratio`` (:class:`oddehd.hydrodynamics.Filament`).
    clamped : bool
        Clamped base instead of a free swimmer.
    elasticity : mapping
        ``ke, ko, kn, kno, kd``.
    modulus : mapping
        ``radii`` (in units of the limit-cycle radius), ``n_phase``,
        ``nu_hat_max_over_2pi``, ``n_nu_hat``.
    progress : callable, optional
        ``progress(done, total)`` after each phase sample.

    Returns
    -------
    xarray.Dataset
    """
    normal_form = build_normal_form(elasticity)
    r_lc = normal_form.limit_cycle_radius
    ds = modulus_on_circles(
        build_filament(filament, elasticity),
        basis,
        normal_form,
        radii=[r_lc * float(r) for r in modulus["radii"]],
        n_phase=int(modulus["n_phase"]),
        nu_hat=nu_hat_grid(modulus["nu_hat_max_over_2pi"], modulus["n_nu_hat"]),
        clamped=bool(clamped),
        progress=progress,
    )
    ds.attrs["limit_cycle_radius"] = r_lc
    return ds


def swimming_dataset(basis, filament, clamped, elasticity, swimming):
    """Free swimming along the limit cycle, base starting at (0, 0).

    ``swimming`` holds ``n_beats``, ``n_steps`` (per beat), ``n_snapshots`` and
    ``initial_angle``, the initial angle of the first link; ``None`` chooses it
    so that the net displacement points along -x (the swimmer moves to the
    left, as drawn in the paper), or 0 for a clamped base.  The dynamics
    commute with rotations, so this choice only rotates the whole trajectory.
    """
    filament = build_filament(filament, elasticity)
    gait = CircleGait.limit_cycle(basis, build_normal_form(elasticity))
    n_beats = int(swimming["n_beats"])

    ds = swim(
        filament,
        gait,
        t_end=n_beats * gait.period,
        n_steps=n_beats * int(swimming["n_steps"]),
        n_snapshots=int(swimming["n_snapshots"]),
        clamped=bool(clamped),
    )
    angle = swimming.get("initial_angle")
    if angle is None:
        dx, dy = float(ds.x[-1] - ds.x[0]), float(ds.y[-1] - ds.y[0])
        angle = float(np.pi - np.arctan2(dy, dx)) if dx or dy else 0.0
    ds = rotate(ds, float(angle))
    ds.attrs["beat_period"] = gait.period
    ds.attrs["initial_angle"] = float(angle)
    return ds


def trajectory_dataset(elasticity, q0, t_end, n_times):
    """Normal-form trajectory from ``q0`` (Fig. 5 inset), with the limit-cycle radius."""
    normal_form = build_normal_form(elasticity)
    q = integrate_normal_form(normal_form, q0, np.linspace(0.0, float(t_end), int(n_times)))
    ds = q.to_dataset()
    ds.attrs["limit_cycle_radius"] = normal_form.limit_cycle_radius
    ds.attrs["limit_cycle_period"] = normal_form.limit_cycle_period
    return ds


def noise_dataset(kind, elasticity, D_r, D_theta, sweep, simulation, histogram):
    """Theory and simulation of the noisy limit cycle for Figs 9 and 10.

    Parameters
    ----------
    kind : {"multiplicative", "additive"}
    elasticity : mapping
        ``ke, ko, kn, kno``.
    D_r, D_theta : float
        Noise strengths of the main case (additive: ``D = D_r``).
    sweep : sequence of float
        Noise strengths ``D`` for Fig. 10 (multiplicative: ``D_r = D_theta = D``).
    simulation : mapping
        ``n_traj, t_burn, t_run, dt, seed, sample_every`` of
        :func:`oddehd.sde.simulate` (the sweep uses an eighth of ``n_traj``).
    histogram : mapping
        ``r_max, n_r, q_max, n_q``.

    Returns
    -------
    xarray.Dataset
    """
    from .noise import NoisyLimitCycle
    from .sde import simulate

    e = {k: float(elasticity[k]) for k in ("ke", "ko", "kn", "kno")}
    if kind == "additive":
        D_theta = D_r
    theory = NoisyLimitCycle(kind=kind, D_r=float(D_r), D_theta=float(D_theta), **e)
    sim_kw = dict(simulation) | dict(histogram)
    sim = simulate(kind, D_r=D_r, D_theta=D_theta, **e, **sim_kw)

    ds = sim.rename({name: f"{name}_sim" for name in sim.data_vars})
    r = ds.r.values
    q1, q2 = np.meshgrid(ds.q1.values, ds.q2.values, indexing="ij")
    rq = np.hypot(q1, q2)
    j1, j2 = theory.current(q1, q2)
    ds["radial_density_theory"] = ("r", theory.radial_density(r),
                                   {"long_name": "steady density of r (per dr)", "units": "1"})
    ds["areal_density_theory"] = (("q1", "q2"), theory.areal_density(rq),
                                  {"long_name": "steady density per dq1 dq2", "units": "1"})
    ds["j1_theory"] = (("q1", "q2"), j1, {"long_name": "probability current, q1", "units": "1"})
    ds["j2_theory"] = (("q1", "q2"), j2, {"long_name": "probability current, q2", "units": "1"})
    scalars = {"r2": theory.moment(2), "r4": theory.moment(4), "J": theory.areal_velocity,
               "entropy_production": theory.entropy_production, "work_rate": theory.work_rate}
    for name, value in scalars.items():
        ds[f"{name}_theory"] = ((), value, {"long_name": f"{name}, closed form", "units": "1"})
    # Entropy production from the simulation: <v D^-1 v> with the sampled radii.
    ep_name, ep_div = (("f_theta2", D_theta) if kind == "multiplicative"
                       else ("r2_f_theta2", D_r))
    ds["entropy_production_sim"] = ((), float(ds[f"{ep_name}_sim"]) / ep_div,
                                    {"long_name": "entropy production, simulated", "units": "1"})
    ds["entropy_production_sim_stderr"] = ((), float(ds[f"{ep_name}_stderr_sim"]) / ep_div,
                                           {"long_name": "its standard error", "units": "1"})
    ds = ds.rename({f"{n}_stderr_sim": f"{n}_sim_stderr" for n in sim.data_vars
                    if not n.endswith("_stderr") and f"{n}_stderr" in sim.data_vars})
    models = [kind] + (["literal"] if kind == "multiplicative" else [])
    ds = ds.merge(_noise_sweep(models, e, sweep, sim_kw))
    ds.attrs = {"kind": kind}
    return ds


def _noise_sweep(models, elasticity, sweep, sim_kw):
    """J and entropy production against the noise strength, theory and simulation."""
    from .noise import NoisyLimitCycle
    from .sde import simulate

    kw = dict(sim_kw) | {"n_traj": max(64, int(sim_kw["n_traj"]) // 8)}
    kind = models[0]
    out = {}
    d = np.asarray(sweep, dtype=float)
    th = [NoisyLimitCycle(kind=kind, D_r=x, D_theta=x, **elasticity) for x in d]
    out["J_theory_sweep"] = ("D", [t.areal_velocity for t in th])
    out["entropy_production_theory_sweep"] = ("D", [t.entropy_production for t in th])
    for model in models:
        sims = [simulate(model, D_r=x, D_theta=x, **elasticity, **kw) for x in d]
        ep = "f_theta2" if model != "additive" else "r2_f_theta2"
        out[f"J_sim_sweep_{model}"] = ("D", [float(s.J) for s in sims])
        out[f"J_sim_sweep_{model}_stderr"] = ("D", [float(s.J_stderr) for s in sims])
        out[f"entropy_production_sim_sweep_{model}"] = ("D", [float(s[ep]) / x
                                                              for s, x in zip(sims, d)])
        out[f"entropy_production_sim_sweep_{model}_stderr"] = (
            "D", [float(s[f"{ep}_stderr"]) / x for s, x in zip(sims, d)])
    # Closed forms on a fine grid too, for smooth curves.
    fine = np.geomspace(d.min(), d.max(), 60)
    th_fine = [NoisyLimitCycle(kind=kind, D_r=x, D_theta=x, **elasticity) for x in fine]
    out["J_theory_fine"] = ("D_fine", [t.areal_velocity for t in th_fine])
    out["entropy_production_theory_fine"] = ("D_fine",
                                             [t.entropy_production for t in th_fine])
    ds = xr.Dataset(out, coords={
        "D": ("D", d, {"long_name": "noise strength", "units": "1"}),
        "D_fine": ("D_fine", fine, {"long_name": "noise strength (fine grid)", "units": "1"}),
    })
    for name in ds.data_vars:
        ds[name].attrs = {"long_name": name.replace("_", " "), "units": "1"}
    return ds


def swimming_formula_dataset(basis, filament, elasticity, radii, n_steps):
    """Swimming formula (Eqs. M05-M05d) against free swimming as the cycle shrinks.

    For each limit-cycle radius ``r`` (``kn = |ke| / r^2``) the filament swims one
    beat along the circle of radius r; its mean body velocity is compared with
    ``F_12 J``, ``J = ko r^2 / 2 + kno r^4 / 2``, ``F_12`` the curvature of the
    connection at the mean shape (:func:`oddehd.gauge.curvature`).
    """
    from .gauge import curvature, mean_body_velocity

    fil = build_filament(filament, elasticity)
    f12 = curvature(fil, basis)
    ko, kno = float(elasticity["ko"]), float(elasticity.get("kno", 0.0))
    radii = np.asarray(radii, dtype=float)
    sim, predicted = [], []
    for r in radii:
        gait = CircleGait(basis.sigma0.values, basis.W.values[:, :2], r, ko + kno * r**2)
        run = swim(fil, gait, gait.period, int(n_steps))
        sim.append(mean_body_velocity(run, gait.period))
        predicted.append(f12 * (ko / 2 * r**2 + kno / 2 * r**4))
    return xr.Dataset(
        {
            "velocity_sim": (("r", "component"), np.array(sim),
                             {"long_name": "mean body velocity, free swimming", "units": "1"}),
            "velocity_formula": (("r", "component"), np.array(predicted),
                                 {"long_name": "F_12 J (Eq. M05d)", "units": "1"}),
            "curvature": ("component", f12,
                          {"long_name": "curvature F_12 of the connection at the mean shape",
                           "units": "1"}),
        },
        coords={"r": ("r", radii, {"long_name": "limit-cycle radius", "units": "1"}),
                "component": ("component", ["v_x", "v_y", "omega"],
                              {"long_name": "body-frame component"})},
    )


def convergence_dataset(model, n_links_values, n_phase_values, nu_hat_max_over_2pi, n_nu_hat):
    """The modulus on the limit cycle against n_links at a fixed physical waveform.

    ``model`` is a config section of a travelling-wave model.  The waveform of
    the paper (orthonormal W, limit cycle r = sqrt(|ke|/kn)) has a relative-angle
    amplitude r sqrt(2/(n-1)), whose curvature grows like sqrt(n); here the
    curvature amplitude is held at the value of the model's own ``n_links`` and
    the basis is scaled to that orbit (W not orthonormal), so that only the
    discretisation changes.  The modulus is also computed for each phase-sample
    count at the model's ``n_links``.

    Returns
    -------
    xarray.Dataset
        ``modulus_real``, ``modulus_imag`` on (``n_links``, ``nu_hat``) and on
        (``n_phase``, ``nu_hat``).
    """
    from .waveforms import travelling_wave

    e = model["elasticity"]
    r_lc = build_normal_form(e).limit_cycle_radius
    n_ref = int(model["n_links"])
    wave = model["waveform"]
    nu = 2 * np.pi * float(wave["wavenumber_over_2pi"])
    # Curvature amplitude and mean curvature of the reference discretisation.
    kappa1 = r_lc * np.sqrt(2.0 / (n_ref - 1)) * n_ref
    kappa0 = float(wave["mean"]) * n_ref
    unit_cycle = dict(e) | {"kn": -float(e["ke"])}  # r = 1 in the scaled basis
    nu_hat = nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat)

    def modulus(n, n_phase):
        sigma = travelling_wave(n, nu, kappa1 / n, mean=kappa0 / n).to_dataset()
        basis = basis_dataset(sigma, scale_to_data_orbit=True)
        fil = dict(model) | {"n_links": n}
        ds = modulus_dataset(basis, {k: fil[k] for k in ("n_links", "sperm_number", "drag_ratio")},
                             model["clamped"], unit_cycle,
                             {"radii": [1.0], "n_phase": n_phase,
                              "nu_hat_max_over_2pi": nu_hat_max_over_2pi, "n_nu_hat": n_nu_hat})
        return ds.isel(r=0)

    by_n = [modulus(int(n), int(model["modulus"]["n_phase"])) for n in n_links_values]
    by_phase = [modulus(n_ref, int(p)) for p in n_phase_values]
    attrs = {"units": "1"}
    return xr.Dataset(
        {
            "modulus_real": (("n_links", "nu_hat"), [d.modulus_real.values for d in by_n],
                             attrs | {"long_name": "Re of the modulus on the limit cycle"}),
            "modulus_imag": (("n_links", "nu_hat"), [d.modulus_imag.values for d in by_n],
                             attrs | {"long_name": "Im of the modulus on the limit cycle"}),
            "modulus_real_phase": (("n_phase", "nu_hat"), [d.modulus_real.values for d in by_phase],
                                   attrs | {"long_name": "Re of the modulus, by phase samples"}),
            "modulus_imag_phase": (("n_phase", "nu_hat"), [d.modulus_imag.values for d in by_phase],
                                   attrs | {"long_name": "Im of the modulus, by phase samples"}),
        },
        coords={
            "n_links": ("n_links", np.asarray(n_links_values, int), {"long_name": "links"}),
            "n_phase": ("n_phase", np.asarray(n_phase_values, int),
                        {"long_name": "phase samples"}),
            "nu_hat": ("nu_hat", nu_hat, {"long_name": "wavenumber across the diagonal",
                                          "units": "rad"}),
        },
    )


def elastic_matrix_dataset(basis, filament, clamped, elasticity, n_phase, nu_hat_max_over_2pi,
                           n_nu_hat):
    """Intrinsic elastic matrix on the limit cycle, its parts and 2-D transform (Fig. 3).

    ``K``, its symmetric and antisymmetric parts on (``s``, ``s_prime``), and
    ``|FFT2(K)|`` on (``nu_s``, ``nu_s_prime``) (fftshifted, radians per length).
    """
    ds = modulus_dataset(basis, filament, clamped, elasticity,
                         {"radii": [1.0], "n_phase": n_phase,
                          "nu_hat_max_over_2pi": nu_hat_max_over_2pi, "n_nu_hat": n_nu_hat})
    k = ds.K.isel(r=0).values
    n = k.shape[0]
    freq = 2 * np.pi * np.fft.fftshift(np.fft.fftfreq(n, d=float(ds.s[1] - ds.s[0])))
    spectrum = np.abs(np.fft.fftshift(np.fft.fft2(k)))
    out = ds.isel(r=0).drop_vars("r")
    out["K_even"] = (("s", "s_prime"), (k + k.T) / 2,
                     {"long_name": "symmetric (reciprocal) part of K", "units": "1"})
    out["K_odd"] = (("s", "s_prime"), (k - k.T) / 2,
                    {"long_name": "antisymmetric (non-reciprocal) part of K", "units": "1"})
    out["K_spectrum"] = (("nu_s", "nu_s_prime"), spectrum,
                         {"long_name": "|2-D Fourier transform of K|", "units": "1"})
    out = out.assign_coords(nu_s=("nu_s", freq, {"long_name": "wavenumber along s",
                                                 "units": "rad"}),
                            nu_s_prime=("nu_s_prime", freq,
                                        {"long_name": "wavenumber along s'", "units": "rad"}))
    return out


def travelling_wave_basis(model, n_links=None):
    """PCA basis of a travelling-wave config section, optionally at another ``n_links``."""
    from .waveforms import travelling_wave

    wave = model["waveform"]
    n = int(model["n_links"] if n_links is None else n_links)
    sigma = travelling_wave(n, 2 * np.pi * float(wave["wavenumber_over_2pi"]),
                            float(wave["amplitude"]), mean=float(wave["mean"]),
                            n_frames=int(wave["n_frames"]))
    return basis_dataset(sigma.to_dataset(), bool(model.get("scale_to_data_orbit", False)))


def modulus_peaks(modulus):
    """Position and height of the odd and even peaks of a modulus, for nu_hat > 0.

    The odd peak is the maximum of the imaginary part; the even peak the extremum of
    the real part of largest magnitude (its sign kept).  Where the real part vanishes
    to rounding (below 1e-9 of the odd peak) its position is NaN.

    Returns
    -------
    xarray.Dataset
        ``odd_position``, ``odd_height``, ``even_position``, ``even_height`` on ``r``
        (positions as nu_hat / 2 pi).
    """
    pos = modulus.sel(nu_hat=modulus.nu_hat > 0)
    k = pos.nu_hat.values / (2 * np.pi)
    im, re = pos.modulus_imag.values, pos.modulus_real.values
    i_odd = np.argmax(im, axis=1)
    i_even = np.argmax(np.abs(re), axis=1)
    rows = np.arange(im.shape[0])
    odd_h, even_h = im[rows, i_odd], re[rows, i_even]
    even_pos = np.where(np.abs(even_h) > 1e-9 * np.abs(odd_h), k[i_even], np.nan)
    attrs = {"units": "1"}
    return xr.Dataset(
        {"odd_position": ("r", k[i_odd], attrs | {"long_name": "odd peak, nu_hat / 2 pi"}),
         "odd_height": ("r", odd_h, attrs | {"long_name": "odd peak height"}),
         "even_position": ("r", even_pos, attrs | {"long_name": "even peak, nu_hat / 2 pi"}),
         "even_height": ("r", even_h, attrs | {"long_name": "even peak height (signed)"})},
        coords={"r": modulus.r},
    )


def sweep_point_dataset(model, sperm_number, wavenumber_over_2pi, n_links):
    """Modulus and its peaks for one point of a parameter sweep of a travelling-wave model.

    ``model`` is the config section (its own values of the three swept
    parameters, if present, are replaced).
    """
    point = dict(model) | {"sperm_number": float(sperm_number), "n_links": int(n_links)}
    point["waveform"] = dict(model["waveform"]) | {
        "wavenumber_over_2pi": float(wavenumber_over_2pi)}
    basis = travelling_wave_basis(point)
    ds = modulus_dataset(basis, {k: point[k] for k in ("n_links", "sperm_number", "drag_ratio")},
                         point["clamped"], point["elasticity"], point["modulus"])
    ds = ds.drop_vars("K").merge(modulus_peaks(ds))
    return ds.expand_dims(sperm_number=[float(sperm_number)],
                          wavenumber_over_2pi=[float(wavenumber_over_2pi)],
                          n_links=[int(n_links)])
