//! Analyses built on `occupant-runtime`: frontal-crash scenarios and the closed loop of van der
//! Laan et al. (ACC 2007) with its pulses, filters and injury criteria ([`crash`]), the choice
//! of the linearization's operating point over a crash ([`scan`]), the estimators run over a
//! recorded crash ([`estimation`]) and in the loop ([`estimate_in_loop`]), and the
//! multi-fidelity modelling: reference responses,
//! replays, sensitivity analysis, identification and robustness ([`identification`]), the
//! ISO/TS 18571 objective rating of one signal against another ([`rating`]), and ISO-MME
//! crash-test data in and out ([`iso_mme`]).
//!
//! The runtime provides the models' simulation, linearization and estimators; this crate adds
//! the models' roles in the paper (the belt force, the pulse, the chest), and what the analyses
//! at rest leave out ([`at_rest`]: the contacts' friction). Each module keeps its
//! own error type; [`AnalysisError`] wraps them, the runtime's
//! [`Error`](occupant_runtime::Error), a [`MissingRole`](roles::MissingRole) and the real-time
//! estimator's [`EstimatorError`](occupant_realtime::EstimatorError) for callers that handle
//! them together: each converts into it by `?`. SI units throughout.
//!
//! # Crash the design model with the belt-force controller
//!
//! The bundled default pulse (15 m/s, 140 ms), conditioned as the CLI's `crash` conditions a
//! pulse file, and the paper's controller C(s) = 5e5/s tracking the optimal a_ref; every error
//! on the way (the pulse's, the crash's, a criterion's) converts into [`AnalysisError`] by `?`:
//!
//! ```
//! use occupant_analysis::crash::{
//!     condition, run_crash, to_g, CrashSettings, Pulse, RecordOptions, Restraint,
//! };
//! use occupant_runtime::System;
//!
//! let system = System::new(&occupant_generated::design::Design);
//! let (pulse, _) = condition(&Pulse::bundled_default()?, &RecordOptions::default())?;
//! let settings = CrashSettings::default();
//! let run = run_crash(&system, &pulse, &Restraint::paper_controller(), &settings)?;
//!
//! // The README's controlled crash: peak CFC 180 chest resultant 15.9 g, a3ms 15.5 g, chest
//! // excursion 0.172 m.
//! assert!((to_g(run.chest_peak()?) - 15.9).abs() < 0.05);
//! assert!((to_g(run.chest_a3ms_cumulative()?) - 15.5).abs() < 0.05);
//! assert!((run.chest_excursion()? - 0.172).abs() < 5e-4);
//! # Ok::<(), occupant_analysis::AnalysisError>(())
//! ```
//!
//! # Linearize, design the estimator and step it in real time
//!
//! [`paper_design`](estimate_in_loop::paper_design) linearizes the settled occupant at rest
//! ([`at_rest::linearize_at_rest`]), solves the Kalman gain for the weights and samples the
//! estimator exactly at the given step; [`EstimatorDesign::realtime`] hands out the
//! `no_std` step of `occupant-realtime`, which allocates nothing. Here it runs over a
//! recorded controlled crash, sample by sample, as a controller's loop would run it:
//!
//! [`EstimatorDesign::realtime`]: occupant_runtime::linear::EstimatorDesign::realtime
//!
//! ```
//! # use std::alloc::{GlobalAlloc, Layout, System as Heap};
//! # use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
//! # struct Counting;
//! # static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
//! # unsafe impl GlobalAlloc for Counting {
//! #     unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
//! #         ALLOCATIONS.fetch_add(1, Relaxed);
//! #         unsafe { Heap.alloc(layout) }
//! #     }
//! #     unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
//! #         unsafe { Heap.dealloc(ptr, layout) }
//! #     }
//! # }
//! # #[global_allocator]
//! # static COUNTING: Counting = Counting;
//! use occupant_analysis::crash::{
//!     condition, run_crash, CrashSettings, Pulse, RecordOptions, Restraint,
//! };
//! use occupant_analysis::estimate_in_loop::paper_design;
//! use occupant_analysis::estimation::{initial_estimate, EstimationSettings};
//! use occupant_analysis::roles::{index, Role};
//! use occupant_runtime::linear::NoiseWeights;
//! use occupant_runtime::System;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let system = System::new(&occupant_generated::design::Design);
//! let info = system.info();
//! let settings = CrashSettings::default();
//! // The pipeline's design: W = 1 and 1e-3, sigma 0.1 mm, sampled at 10 kHz.
//! let design = paper_design(&system, &settings, NoiseWeights::default(), 1e-4)?;
//! let (pulse, _) = condition(&Pulse::bundled_default()?, &RecordOptions::default())?;
//! let run = run_crash(&system, &pulse, &Restraint::paper_controller(), &settings)?;
//!
//! let estimator = design.realtime(&system);
//! // The paper's start: (1 ± 0.2)(x(t0) - x*), signs from seed 1.
//! let start = EstimationSettings::default();
//! let x0 = initial_estimate(&run.settling().state(), &design.model.x_star, &start);
//! let mut dx: Vec<f64> = (x0 - &design.model.x_star).iter().copied().collect();
//! let mut scratch = vec![0.0; estimator.scratch_len()];
//! let (mut estimated, mut y) = (vec![0.0; info.ny()], [0.0]);
//! let belt = design.model.channels.y[0];
//! let chest = index(info, Role::ChestResultant, "this example")?;
//! let (from, to) = (run.window().trigger + 0.02, run.window().end);
//! let (mut belt_error, mut chest_squares, mut count) = (0.0f64, 0.0, 0);
//!
//! let before = ALLOCATIONS.load(Relaxed); // a counting global allocator, hidden here
//! for k in 0..run.len() {
//!     let (t, truth) = (run.times()[k], run.outputs(k));
//!     y[0] = truth[belt];
//!     // The outputs at the estimate from the samples before this one, then the update.
//!     estimator.step(&mut dx, &mut scratch, run.inputs(k), &y, &mut estimated)?;
//!     belt_error = belt_error.max((estimated[belt] - truth[belt]).abs());
//!     if (from..=to).contains(&t) {
//!         chest_squares += (estimated[chest] - truth[chest]).powi(2);
//!         count += 1;
//!     }
//! }
//! assert_eq!(ALLOCATIONS.load(Relaxed), before, "the loop allocates nothing");
//!
//! // The README's LTI estimator on the default pulse: the belt displacement within 1 % of
//! // its peak from the first sample, the chest resultant's RMS error 44.4 % of its peak.
//! let peak = |j: usize| (0..run.len()).map(|k| run.outputs(k)[j].abs()).fold(0.0, f64::max);
//! assert!(belt_error < 0.01 * peak(belt));
//! let chest_rms = (chest_squares / count as f64).sqrt() / peak(chest);
//! assert!((chest_rms - 0.444).abs() < 0.005, "{chest_rms}");
//! # Ok(())
//! # }
//! ```
//!
//! # Run the paper's pipeline
//!
//! [`pipeline::run_pipeline`] is what the CLI's default command computes, returned as data
//! (the CLI only renders it); [`pipeline::PipelineSettings::default`] is the CLI's default
//! run. Here without the estimate-in-the-loop comparison's 21 scenarios and the three other
//! pulses, which take most of its time:
//!
//! ```
//! use occupant_analysis::crash::LabelledPulse;
//! use occupant_analysis::pipeline::{run_pipeline, PipelineSettings};
//! use occupant_runtime::System;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let system = System::new(&occupant_generated::design::Design);
//! let settings = PipelineSettings {
//!     loop_scenarios: Vec::new(),
//!     other_pulses: Vec::new(),
//!     ..PipelineSettings::default()
//! };
//! let result = run_pipeline(&system, &LabelledPulse::bundled_default()?, &settings)?;
//!
//! // The README's estimators on the default pulse: the chest resultant's RMS error over the
//! // error window, relative to its peak, 44.4 % (LTI) and 1.1 % (EKF).
//! let runs = &result.estimators;
//! assert!((runs.lti.scores.chest - 0.444).abs() < 5e-4);
//! assert!((runs.ekf.scores.chest - 0.011).abs() < 5e-4);
//! // The scan's operating point: the settled occupant, tau = 0.
//! assert_eq!(result.model().time, 0.0);
//! # Ok(())
//! # }
//! ```

pub mod at_rest;
pub mod crash;
pub mod cross_model;
mod error;
pub mod estimate_in_loop;
pub mod estimation;
pub mod identification;
pub mod iso_mme;
pub mod oblique;
pub mod pipeline;
pub mod rating;
pub mod roles;
pub mod scan;

pub use error::{AnalysisError, Result};
