# The smallest config that still runs every rule (as PyPSA-Eur's config/test/): merged
# over config/config.yaml by `snakemake --configfile config/test/config.yaml`.  The
# tests use it where the workflow's behaviour, not the figures' physics, is checked:
# identical reruns, completion after a kill, the generic-cluster executor.
plotting:
  dpi: 50
limit_cycle_trajectory:
  n_times: 101
sinusoidal: &small_model
  n_links: 12
  waveform: {n_frames: 16}
  modulus: {n_phase: 8, n_nu_hat: 41}
  swimming: {n_steps: 40, n_snapshots: 4}
chlamydomonas: *small_model
human_sperm:
  n_links: 12
  modulus: {n_phase: 8, n_nu_hat: 41}
  swimming: {n_steps: 40, n_snapshots: 4}
  dresdner_katz: {n_frames: 16, n_points: 201}
  noise_fit:
    noise: [multiplicative]
    estimators: [linear]
    select_model: false
    simulation: {n_traj: 64, n_periods: 10, steps_per_period: 40}
  modulus_from_data: {n_phase: 8, n_nu_hat: 41, n_draws: 40, n_bootstrap: 2}
  swimming_3d: {models: [rft, stokeslets_head], head_scales: [1.0], n_blocks: 2, n_phase: 8, head_points: 40}
noise:
  sweep: [0.3]
  simulation: {n_traj: 512, t_burn: 1.0, t_run: 5.0, dt: 0.01}
hydrodynamics:
  stokeslets_head: {model: stokeslets, head_radius: 0.05, filament_radius: 0.03, points_per_link: 3, head_points: 40}
fig14:
  models: [rft, stokeslets_head]
  n_phase: 4
  n_nu_hat: 21
verification:
  elastic_matrix: {n_links: 5, n_phase: 8}
  swimming_formula: {radii: [0.1, 0.2], n_steps: 40}
  convergence: {n_links: [8, 12], n_phase: [2, 4], n_nu_hat: 21}
sweeps:
  points_per_job: 3
  sinusoidal: {sperm_number: [3.0], wavenumber_over_2pi: [1.0, 1.5], n_links: [12], hydrodynamics: [rft, stokeslets_head]}
  chlamydomonas: {sperm_number: [1.0, 2.0], wavenumber_over_2pi: [1.0], n_links: [12]}
