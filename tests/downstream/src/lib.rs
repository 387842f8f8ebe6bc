//! A downstream user of the generated dynamics: it links `occupant-generated`,
//! `occupant-runtime`, `occupant-analysis` and `occupant-realtime`, and no Symbolica, so
//! building it proves that the generated equations of motion and the analyses need none. Its
//! tests (in `tests/`) are the oracle tests of the generated equations, and the paper's
//! pipeline run through the library (`tests/pipeline.rs`).

use occupant_generated::double_pendulum::DoublePendulum;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, Result, SimulationSettings,
    System,
};

/// Relative tolerance of [`simulate_double_pendulum`]'s integrator.
pub const RTOL: f64 = 1e-10;
/// Absolute tolerance (rad, rad/s) of [`simulate_double_pendulum`]'s integrator.
pub const ATOL: f64 = 1e-12;

/// Simulates the spec's double pendulum (default parameters, initial state from the spec) for
/// `duration` s with adaptive Dormand-Prince at [`RTOL`] / [`ATOL`], and returns the final state
/// `[theta1, theta2, theta1', theta2']` (rad, rad/s).
pub fn simulate_double_pendulum(duration: f64) -> Result<[f64; 4]> {
    let system = System::new(&DoublePendulum);
    let (q0, qd0) = system.initial_state();
    let inputs = ConstantInputs::new(system.info(), Vec::new())?;
    let settings = SimulationSettings {
        duration,
        output_interval: duration,
        method: Method::DormandPrince(DormandPrince {
            rtol: RTOL,
            atol: AbsoluteTolerance::Uniform(ATOL),
            ..DormandPrince::default()
        }),
    };
    let trajectory = simulate(&system, &inputs, &q0, &qd0, &settings)?;
    let last = trajectory.len() - 1;
    let (q, qd) = (trajectory.q(last), trajectory.qd(last));
    Ok([q[0], q[1], qd[0], qd[1]])
}
