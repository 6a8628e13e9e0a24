$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of the oddehd workflow.  Units follow the paper: flagellum
  length 1, time 1/|ko|, force from |ke|.  Unknown keys are errors.
type: object
additionalProperties: false

$defs:
  sweep:
    type: object
    additionalProperties: false
    default: {}
    description: Grid of one sweep (the product of the lists).
    properties:
      hydrodynamics:
        type: array
        items: {type: string}
        minItems: 1
        default: [rft]
        description: Hydrodynamic models (names in the hydrodynamics section).
      sperm_number:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [3.0]
        description: Sperm numbers.
      wavenumber_over_2pi:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [1.5]
        description: Wavenumbers nu / 2 pi of the waveform.
      n_links:
        type: array
        items: {type: integer, minimum: 3}
        minItems: 1
        default: [40]
        description: Discretisations.
  hydrodynamic_model:
    type: object
    additionalProperties: false
    required: [model]
    description: One hydrodynamic model of the filament (oddehd.hydrodynamics.Filament).
    properties:
      model:
        enum: [rft, stokeslets]
        description: >-
          Local resistive force theory, or regularized Stokeslets (Cortez, Fauci &
          Medovikov 2005; nonlocal, head-flagellum interaction included).
      head_radius:
        type: number
        minimum: 0
        default: 0.0
        description: >-
          Radius of a rigid spherical head behind the base (flagellum lengths; 0 -
          none; human sperm about 0.05).  With a clamped base it is a fixed cell body.
      filament_radius:
        type: number
        exclusiveMinimum: 0
        default: 0.01
        description: >-
          Flagellum radius (flagellum lengths; human sperm about 0.01); it sets the
          viscosity from the sperm number (oddehd.hydrodynamics.viscosity) and the
          Stokeslets' blob.
      points_per_link:
        type: integer
        minimum: 1
        default: 5
        description: Stokeslets along each link.
      head_points:
        type: integer
        minimum: 8
        default: 200
        description: Surface Stokeslets of the head.
  limit_cycle_elasticity:
    type: object
    additionalProperties: false
    default: {}
    description: Nonlinear odd elasticity of the (q1, q2) limit-cycle block (Eq. M11b).
    properties:
      ke:
        type: number
        exclusiveMaximum: 0
        default: -1.0
        description: Even linear elasticity; must be negative for a limit cycle.
      ko:
        type: number
        not: {const: 0}
        default: 1.0
        description: Odd linear elasticity (phase speed); non-zero.
      kn:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: Even nonlinear elasticity; positive so that the limit cycle r**2 = |ke|/kn exists.
      kno:
        type: number
        default: 0.0
        description: Odd nonlinear elasticity.
      kd:
        type: number
        minimum: 0
        default: 0.0
        description: Damping of the modes outside the (q1, q2) plane.
  waveform:
    type: object
    additionalProperties: false
    default: {}
    description: Travelling wave sigma = C0 + C1 sin(nu s - omega t) fed to the PCA.
    properties:
      wavenumber_over_2pi:
        type: number
        exclusiveMinimum: 0
        default: 1.5
        description: nu / 2 pi (waves per flagellum length).
      mean:
        type: number
        default: 0.0
        description: C0, the mean relative angle per joint (rad).
      amplitude:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: C1 of the data fed to the PCA (rad); the limit cycle r = sqrt(|ke|/kn) fixes the simulated amplitude.
      n_frames:
        type: integer
        minimum: 3
        default: 64
        description: Frames sampled uniformly over one period.
  modulus:
    type: object
    additionalProperties: false
    default: {}
    description: Odd-bending modulus averaged over circles in the (q1, q2) plane.
    properties:
      radii:
        type: array
        items: {type: number, minimum: 0}
        minItems: 1
        default: [1.0]
        description: >-
          Radii of the circles in units of the limit-cycle radius sqrt(|ke|/kn)
          (0 is the mean shape, 1 the limit cycle).
      n_phase:
        type: integer
        minimum: 1
        default: 64
        description: Phase samples on each circle.
      nu_hat_max_over_2pi:
        type: number
        exclusiveMinimum: 0
        default: 4.0
        description: The modulus is sampled for nu_hat / 2 pi in [-max, max].
      n_nu_hat:
        type: integer
        minimum: 3
        default: 321
        description: Number of nu_hat samples.
  swimming:
    type: object
    additionalProperties: false
    default: {}
    description: Free swimming along the limit cycle (RK4 in the lab frame).
    properties:
      n_beats:
        type: integer
        minimum: 1
        default: 1
        description: Number of beats simulated.
      n_steps:
        type: integer
        minimum: 4
        default: 400
        description: RK4 steps per beat.
      n_snapshots:
        type: integer
        minimum: 1
        default: 16
        description: Centreline snapshots per simulation (equally spaced in time).
      initial_angle:
        type: [number, "null"]
        default: null
        description: >-
          Initial angle of the first link (rad); the base starts at (0, 0).  null
          chooses it so that the net displacement points along -x.
  model:
    type: object
    description: >-
      A flagellum model - N-link filament, waveform, elasticity, outputs.  Each
      section closes it with unevaluatedProperties, so unknown keys are errors.
    properties:
      n_links:
        type: integer
        minimum: 3
        default: 80
        description: Number of rigid links (n_links - 1 relative angles).
      sperm_number:
        type: number
        exclusiveMinimum: 0
        default: 3.0
        description: Sp = (xi_perp |ko| / |ke|)^(1/4) with length 1.
      drag_ratio:
        type: number
        exclusiveMinimum: 0
        default: 0.5
        description: xi_par / xi_perp (1/2 is the slender-body value).
      clamped:
        type: boolean
        default: false
        description: Clamp the base (position and angle of the first link fixed) instead of free swimming.
      hydrodynamics:
        type: string
        default: rft
        description: Hydrodynamic model (a name in the hydrodynamics section); the paper's is rft.
      scale_to_data_orbit:
        type: boolean
        default: false
        description: >-
          Scale the two leading PCA modes so that the data's mean orbit is the
          unit circle (W is then not orthonormal); false keeps W orthonormal, so
          that the limit cycle fixes the waveform's amplitude.
      elasticity:
        $ref: "#/$defs/limit_cycle_elasticity"
        default: {}
      modulus: {$ref: "#/$defs/modulus"}
      swimming: {$ref: "#/$defs/swimming"}

properties:
  plotting:
    type: object
    additionalProperties: false
    default: {}
    description: Figure output settings (changing them reruns only plots).
    properties:
      dpi:
        type: integer
        minimum: 50
        maximum: 1200
        default: 200
        description: Resolution of the PNG figures.
  limit_cycle_trajectory:
    type: object
    additionalProperties: false
    default: {}
    description: Fig. 5 inset, a trajectory of the normal form starting near the origin.
    properties:
      elasticity:
        $ref: "#/$defs/limit_cycle_elasticity"
        default: {}
      q0:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.05, 0.0]
        description: Initial point (q1, q2); not the origin, which is a fixed point.
        not: {const: [0, 0]}
      t_end:
        type: number
        exclusiveMinimum: 0
        default: 40.0
        description: Final time.
      n_times:
        type: integer
        minimum: 2
        default: 2001
        description: Number of output times.
  sinusoidal:
    $ref: "#/$defs/model"
    properties:
      waveform: {$ref: "#/$defs/waveform"}
    unevaluatedProperties: false
    default: {}
    description: Fig. 6, sinusoidal sperm flagellum (paper Sec. V.B).
  chlamydomonas:
    $ref: "#/$defs/model"
    properties:
      waveform: {$ref: "#/$defs/waveform"}
    unevaluatedProperties: false
    default: {}
    description: Fig. 7, clamped Chlamydomonas flagellum, sigma = C0 + C1 sin(nu s - omega t) (Sec. V.C).
  human_sperm:
    $ref: "#/$defs/model"
    unevaluatedProperties: false
    default: {}
    description: >-
      Fig. 8 and Fig. 2, human sperm: public 3-D centreline data (when data_path
      is set) and the Dresdner-Katz model waveform, through one pipeline (Sec. V.D).
    properties:
      data_path:
        type: ["string", "null"]
        default: data/human_sperm/head_fixed_frame_smoothed.mat
        description: >-
          MATLAB/NetCDF/CSV waveform file; the default is the public CC0 data set
          shipped in data/human_sperm/; null skips the data figures.
      data_sha256:
        type: ["string", "null"]
        pattern: "^[0-9a-fA-F]{64}$"
        default: 2626a5a663a495561a1564d2c332c0544a14f5f489cf846cc7c14176606cd303
        description: >-
          SHA-256 of data_path, checked before any job runs (the default is that of
          the shipped file, see data/human_sperm/SHA256SUMS); null skips the check.
      data:
        type: object
        additionalProperties: false
        default: {}
        description: How the measured centreline becomes relative angles.
        properties:
          frame_rate:
            type: number
            exclusiveMinimum: 0
            default: 90.0
            description: Frames per second (MATLAB files carry no time axis).
          cell:
            type: ["integer", "null"]
            minimum: 0
            default: null
            description: Cell of the MATLAB cell arrays to use (null - the only non-empty one).
          smoothing_degree:
            type: ["integer", "null"]
            minimum: 1
            default: 5
            description: Degree of the Legendre fit of the tangent angle along s (null - no smoothing).
          plane_angle:
            type: ["number", "null"]
            default: null
            description: >-
              Projection plane through the head axis, as its direction in (y, z)
              in degrees; null picks the plane in which the beat is most
              two-dimensional.
      dresdner_katz:
        type: object
        additionalProperties: false
        default: {}
        description: Model waveform y = (a x + b) sin(k x - t) - b sin(-t).
        properties:
          a: {type: number, default: 0.1087, description: Amplitude growth along x.}
          b: {type: number, default: 0.0543, description: Amplitude at the base.}
          k: {type: number, exclusiveMinimum: 0, default: 6.283185307179586, description: Wavenumber.}
          n_frames: {type: integer, minimum: 8, default: 64, description: Frames over one period.}
          n_points:
            type: integer
            minimum: 50
            default: 2001
            description: Samples along x used to compute the tangent angle.
      noise_fit:
        type: object
        additionalProperties: false
        default: {}
        description: >-
          Fig. 13 (beyond the paper): the stochastic normal form inferred from the
          data's q(t) with StochasticForceInference (oddehd.inference).
        properties:
          noise:
            type: array
            items: {enum: [additive, multiplicative]}
            minItems: 1
            uniqueItems: true
            default: [additive, multiplicative]
            description: Noise models to fit (both are drawn in Fig. 13).
          estimators:
            type: array
            items: {enum: [linear, parametric]}
            minItems: 1
            uniqueItems: true
            default: [linear, parametric]
            description: >-
              SFI estimator families; the figure uses the one recommended for the
              sampling (parametric below 20 samples per beat).
          select_model:
            type: boolean
            default: true
            description: >-
              Sparsify a general cubic drift with PASTIS: does the data support terms
              beyond the normal form?
          simulation:
            type: object
            additionalProperties: false
            default: {}
            description: Simulation of each inferred SDE (Fig. 13 b).
            properties:
              n_traj: {type: integer, minimum: 64, default: 256, description: Trajectories.}
              n_periods: {type: integer, minimum: 10, default: 200, description: Beat periods per trajectory, after a tenth as many of burn-in.}
              steps_per_period: {type: integer, minimum: 20, default: 200, description: Heun steps per beat period.}
              seed: {type: integer, minimum: 0, default: 20261215, description: Seed of the simulation.}
          histogram:
            type: object
            additionalProperties: false
            default: {}
            description: Radial histograms and drift grid (in units of the mean orbit).
            properties:
              r_max: {type: number, exclusiveMinimum: 0, default: 2.0, description: Largest radius of the histograms.}
              n_r: {type: integer, minimum: 5, default: 25, description: Radial bins.}
              q_max: {type: number, exclusiveMinimum: 0, default: 1.8, description: Half-width of the drift-field grid.}
              n_q: {type: integer, minimum: 5, default: 25, description: Grid points per axis.}
  noise:
    type: object
    additionalProperties: false
    default: {}
    description: Figs 9 and 10, the noisy limit cycle (Appendices A and B).
    properties:
      elasticity:
        type: object
        additionalProperties: false
        default: {}
        description: Normal form of the (q1, q2) plane.
        properties:
          ke: {type: number, default: -1.0, description: Even linear elasticity.}
          ko: {type: number, default: 1.0, description: Odd linear elasticity.}
          kn: {type: number, exclusiveMinimum: 0, default: 1.0, description: Even nonlinear elasticity.}
          kno: {type: number, default: 1.0, description: Odd nonlinear elasticity.}
      D_r:
        type: number
        exclusiveMinimum: 0
        default: 0.3
        description: Amplitude diffusion (the additive model's D).
      D_theta:
        type: number
        exclusiveMinimum: 0
        default: 0.3
        description: Phase diffusion of the multiplicative model.
      sweep:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [0.05, 0.1, 0.2, 0.3, 0.5, 0.8]
        description: Noise strengths D of Fig. 10.
      simulation:
        type: object
        additionalProperties: false
        default: {}
        description: SDE engine settings (oddehd.sde.simulate); the sweep uses n_traj / 8.
        properties:
          n_traj: {type: integer, minimum: 256, default: 4096, description: Trajectories.}
          t_burn: {type: number, minimum: 0, default: 10.0, description: Discarded transient.}
          t_run: {type: number, exclusiveMinimum: 0, default: 100.0, description: Averaging time.}
          dt: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.002, description: Time step.}
          seed: {type: integer, minimum: 0, default: 20261214, description: Random seed.}
          sample_every:
            type: integer
            minimum: 1
            default: 10
            description: Steps between samples of moments, histograms and current.
      histogram:
        type: object
        additionalProperties: false
        default: {}
        description: Bins of the simulated histograms.
        properties:
          r_max: {type: number, exclusiveMinimum: 0, default: 3.0, description: Largest radius.}
          n_r: {type: integer, minimum: 5, default: 60, description: Radial bins.}
          q_max: {type: number, exclusiveMinimum: 0, default: 2.5, description: Half-width of the (q1, q2) grid.}
          n_q: {type: integer, minimum: 5, default: 40, description: Bins per axis.}
  hydrodynamics:
    type: object
    default: {rft: {model: rft}}
    description: >-
      Named hydrodynamic models, referred to by each model section's hydrodynamics
      key, by fig14.models and by the sweeps (beyond the paper).
    additionalProperties: {$ref: "#/$defs/hydrodynamic_model"}
  fig14:
    type: object
    additionalProperties: false
    default: {}
    description: >-
      Fig. 14 (beyond the paper): the modulus of the sinusoid and of the human sperm
      model waveform on its limit cycle under several hydrodynamic models.
    properties:
      models:
        type: array
        items: {type: string}
        minItems: 1
        default: [rft]
        description: Hydrodynamic models compared (names in the hydrodynamics section).
      sinusoidal_radii:
        type: array
        items: {type: number, minimum: 0}
        minItems: 1
        default: [0.0, 1.0]
        description: Circles of the sinusoid drawn, in units of the limit-cycle radius.
      n_phase: {type: integer, minimum: 1, default: 32, description: Phase samples per circle.}
      nu_hat_max_over_2pi: {type: number, exclusiveMinimum: 0, default: 4.0, description: Largest nu_hat / 2 pi.}
      n_nu_hat: {type: integer, minimum: 3, default: 161, description: Samples of nu_hat.}
  sweeps:
    type: object
    additionalProperties: false
    default: {}
    description: >-
      Parameter sweeps of the travelling-wave models (one job per point).  Each
      point is the model's section with sperm_number, the wavenumber and n_links
      replaced; the modulus is computed on the model's modulus.radii.
    properties:
      sinusoidal: {$ref: "#/$defs/sweep"}
      chlamydomonas: {$ref: "#/$defs/sweep"}
  verification:
    type: object
    additionalProperties: false
    default: {}
    description: Fig. 3 (real elastic matrix), Fig. 11 (swimming formula), Fig. 12 (convergence).
    properties:
      elastic_matrix:
        type: object
        additionalProperties: false
        default: {}
        description: Fig. 3, the sinusoidal model's K on its limit cycle at a small n_links.
        properties:
          n_links: {type: integer, minimum: 3, default: 11, description: Links (n_links - 1 joints).}
          n_phase: {type: integer, minimum: 1, default: 64, description: Phase samples.}
      swimming_formula:
        type: object
        additionalProperties: false
        default: {}
        description: Fig. 11, Eq. M05d against free swimming of the sinusoid as r -> 0.
        properties:
          radii:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 2
            default: [0.025, 0.05, 0.1, 0.2, 0.4]
            description: Limit-cycle radii (kn = |ke| / r^2).
          n_steps: {type: integer, minimum: 8, default: 200, description: RK4 steps per beat.}
      convergence:
        type: object
        additionalProperties: false
        default: {}
        description: Fig. 12, the modulus against n_links (fixed physical waveform) and phase samples.
        properties:
          n_links:
            type: array
            items: {type: integer, minimum: 3}
            minItems: 2
            default: [20, 40, 80, 160]
            description: Discretisations compared.
          n_phase:
            type: array
            items: {type: integer, minimum: 1}
            minItems: 2
            default: [4, 8, 16, 32, 64]
            description: Phase-sample counts compared (at the model's n_links).
          nu_hat_max_over_2pi: {type: number, exclusiveMinimum: 0, default: 4.0, description: Range of nu_hat / 2 pi.}
          n_nu_hat: {type: integer, minimum: 3, default: 161, description: nu_hat samples.}
