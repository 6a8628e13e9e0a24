# Parameters of every figure.  Validated against workflow/schemas/config.schema.json
# (descriptions and defaults are there).  Units: flagellum length 1, time 1/|ko|,
# force from |ke| (paper Sec. V.B).

plotting:
  dpi: 200

# Fig. 5 inset: a trajectory of the normal form spiralling onto the limit cycle.
limit_cycle_trajectory:
  elasticity: {ke: -1.0, ko: 1.0, kn: 1.0, kno: 0.0}
  q0: [0.05, 0.0]
  t_end: 40.0
  n_times: 2001

# Fig. 6: sinusoidal flagellum, sigma = C1 sin(nu s - omega t), free swimming.
sinusoidal:
  n_links: 80
  sperm_number: 3.0
  drag_ratio: 0.5
  clamped: false
  hydrodynamics: rft
  waveform:
    wavenumber_over_2pi: 1.5
    mean: 0.0
    amplitude: 1.0
    n_frames: 64
  elasticity: {ke: -1.0, ko: 1.0, kn: 1.0, kno: 0.0, kd: 0.0}
  modulus:
    radii: [0.0, 1.0, 1.5]
    n_phase: 64
    nu_hat_max_over_2pi: 4.0
    n_nu_hat: 321
  swimming:
    n_beats: 1
    n_steps: 400
    n_snapshots: 16
    initial_angle: null  # null: orient so that the swimmer moves along -x

# Fig. 7: Chlamydomonas, sigma = C0 + C1 sin(nu s - omega t), base clamped at (0, 0).
chlamydomonas:
  n_links: 80
  sperm_number: 1.0
  drag_ratio: 0.5
  clamped: true
  hydrodynamics: rft
  waveform:
    wavenumber_over_2pi: 1.0
    mean: -0.025  # C0 = -1/40 per joint
    amplitude: 1.0
    n_frames: 64
  elasticity: {ke: -1.0, ko: 1.0, kn: 6.25, kno: 0.0, kd: 0.0}
  modulus:
    radii: [1.0]  # the limit cycle, r = sqrt(|ke|/kn) = 0.4
    n_phase: 64
    nu_hat_max_over_2pi: 4.0
    n_nu_hat: 321
  swimming:
    n_beats: 1
    n_steps: 400
    n_snapshots: 16
    initial_angle: null

# Fig. 8 and Fig. 2: human sperm.  The paper's data are private; we use public CC0 data
# (Gadelha lab, 3-D head-fixed centreline; see docs/human_sperm.md) and the
# Dresdner-Katz model waveform, both through the same pipeline.
human_sperm:
  data_path: data/human_sperm/head_fixed_frame_smoothed.mat  # shipped CC0 data; null: no data figures
  data_sha256: 2626a5a663a495561a1564d2c332c0544a14f5f489cf846cc7c14176606cd303  # checked before use
  n_links: 80
  sperm_number: 3.0
  drag_ratio: 0.5
  clamped: false
  hydrodynamics: rft
  scale_to_data_orbit: true  # the limit cycle is the data's mean orbit
  data:
    frame_rate: 90.0
    cell: null
    smoothing_degree: 5
    plane_angle: null
    denoise: spline  # the tracker's points smoothed first (a smoothed record is kept as it is)
    frame: auto  # a laboratory-frame record is brought into the cell's frame
  dresdner_katz: {a: 0.1087, b: 0.0543, k: 6.283185307179586, n_frames: 64, n_points: 2001}
  # Fig. 13 (beyond the paper): the noisy limit cycle inferred from the data (SFI).
  noise_fit:
    noise: [additive, multiplicative]
    estimators: [linear, parametric]
    select_model: true
    simulation: {n_traj: 256, n_periods: 200, steps_per_period: 200, seed: 20261215}
    histogram: {r_max: 2.0, n_r: 25, q_max: 1.8, n_q: 25}
  # Fig. 15 (beyond the paper): the odd-bending modulus in pN um2 from the record alone
  # (constants fitted as in Fig. 13, physical units from the viscosity and the measured
  # length; docs/odd_modulus_from_data.md).
  modulus_from_data:
    viscosity_pa_s: 0.0007  # water at 37 C; the modulus is linear in it
    flagellum_radius_um: 0.25
    noise: multiplicative
    estimator: parametric
    kd: 0.1  # kd_per_s = kd |ko|
    n_phase: 64
    nu_hat_max_over_2pi: 4.0
    n_nu_hat: 321
    n_draws: 400
    n_bootstrap: 40
    block_beats: 2.0
    seed: 20261217
    bending_rigidity_pn_um2: [1000.0, 10000.0]  # literature range (docs)
  # Fig. 17 (beyond the paper): the cell's swimming in 3-D predicted from its beat (this
  # record, in the cell's frame) and measured from its laboratory-frame record
  # (docs/swimming_3d.md).
  swimming_3d:
    lab_path: data/human_sperm/lab_frame_raw.mat  # null: the prediction only
    lab_sha256: 7cdfd3de9fd292a5ced6a73f32e5f916cfc5183a360352d5ca15d8379cda5124
    models: [rft, rft_head, stokeslets_head]
    head_axes_um: [4.5, 2.8, 1.12]  # the upstream reconstruction's human head
    head_scales: [0.8, 1.0, 1.2]
    n_blocks: 4
    n_harmonics: 4
    n_phase: 32
    substeps: 2
    head_points: 150
  elasticity: {ke: -1.0, ko: 1.0, kn: 1.0, kno: 0.0, kd: 0.1}
  modulus:
    radii: [1.0]
    n_phase: 64
    nu_hat_max_over_2pi: 4.0
    n_nu_hat: 321
  swimming:
    n_beats: 1
    n_steps: 400
    n_snapshots: 16
    initial_angle: null

# Records analysed one by one (beyond the paper): each row of the samples sheet (its
# columns: workflow/schemas/samples.schema.json) is one job, the modulus from the record
# alone (Fig. 15's method, its other settings human_sperm's) after denoising the tracker's
# points and bringing a laboratory-frame record into the cell's frame
# (docs/raw_records.md); results/samples/<sample>/.  The default rows are the public
# cell's four records.  Fig. 16 sets the records of one cell side by side.
samples:
  sheet: config/samples.tsv  # null: no samples, no Fig. 16
  fig16:
    cell: public_sperm_8
    reference: smoothed_head_fixed  # the band the others are compared with
    frame_sample: raw_head_fixed  # one of its frames drawn raw, denoised, and the reference's
    frame: 100

# Figs 9 and 10: noisy limit cycle (Appendices A, B).  Multiplicative noise is noise on
# ke and ko (Ma et al.); additive noise uses D = D_r.  Fig. 10 sweeps D (multiplicative:
# D_r = D_theta = D) and also simulates Eq. A02's tensor read literally.
noise:
  elasticity: {ke: -1.0, ko: 1.0, kn: 1.0, kno: 1.0}
  D_r: 0.3
  D_theta: 0.3
  sweep: [0.05, 0.1, 0.2, 0.3, 0.5, 0.8]
  simulation: {n_traj: 4096, t_burn: 10.0, t_run: 100.0, dt: 0.002, seed: 20261214, sample_every: 10}
  histogram: {r_max: 3.0, n_r: 60, q_max: 2.5, n_q: 40}

# Hydrodynamic models by name (beyond the paper).  Each model section above uses one
# (hydrodynamics: rft, the paper's); Fig. 14 compares those in fig14.models; sweeps can
# take several.  Human sperm: head radius ~ 0.05, flagellum radius ~ 0.01 flagellum lengths.
hydrodynamics:
  rft: {model: rft, head_radius: 0.0, filament_radius: 0.01, points_per_link: 5, head_points: 200}
  rft_head: {model: rft, head_radius: 0.05, filament_radius: 0.01, points_per_link: 5, head_points: 200}
  stokeslets: {model: stokeslets, head_radius: 0.0, filament_radius: 0.01, points_per_link: 5, head_points: 200}
  stokeslets_head: {model: stokeslets, head_radius: 0.05, filament_radius: 0.01, points_per_link: 5, head_points: 200}

# Fig. 14: the sinusoid (r = 0 and the limit cycle) and the human sperm model waveform
# (its limit cycle) under each model.
fig14:
  models: [rft, rft_head, stokeslets, stokeslets_head]
  sinusoidal_radii: [0.0, 1.0]
  n_phase: 32
  nu_hat_max_over_2pi: 4.0
  n_nu_hat: 161

# Verification (paper Sec. IV, Eqs. M04-M05d): Fig. 3 with a real K, the swimming formula
# (Fig. 11) and convergence of the modulus (Fig. 12).  They use the sinusoidal and
# Chlamydomonas sections for the physics.
verification:
  elastic_matrix: {n_links: 11, n_phase: 64}
  swimming_formula: {radii: [0.025, 0.05, 0.1, 0.2, 0.4], n_steps: 200}
  convergence: {n_links: [20, 40, 80, 160], n_phase: [4, 8, 16, 32, 64], nu_hat_max_over_2pi: 4.0, n_nu_hat: 161}

# Parameter sweeps: every point of the product of the wavenumbers, n_links, drag_ratio
# (if given; else the section's) and hydrodynamic models is computed once (at Sp = 1; the
# sperm numbers follow by the exact Sp^4 law), in blocks of points_per_job points per job;
# then one combined Dataset per model and the summary figure
# figures/sweep_sinusoidal.{pdf,png} (peaks against the wavenumber).
sweeps:
  points_per_job: 50
  elastic_matrices: false
  sinusoidal:
    sperm_number: [2.0, 3.0, 4.0]
    wavenumber_over_2pi: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5]
    n_links: [40]
    hydrodynamics: [rft, rft_head]
  chlamydomonas:
    sperm_number: [1.0, 2.0]
    wavenumber_over_2pi: [1.0]
    n_links: [40]
    hydrodynamics: [rft]
