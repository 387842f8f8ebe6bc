//! Multi-fidelity modelling (van der Laan et al., ACC 2007, sections I-D and III): reference
//! responses from a higher-fidelity model or a file, the open-loop replay of a model on a
//! reference run's inputs, the sensitivity analysis that decides which elements a design model
//! keeps, and the identification of its uncertain parameters by Levenberg-Marquardt.

mod error;
mod experiment;
mod fit;
mod levenberg_marquardt;
mod multistart;
mod parallel;
mod replay;
mod responses;
mod responses_csv;
mod robustness;
mod sensitivity;

pub use error::{IdentificationError, Result};
pub use experiment::{
    departure_time, filter, relative_rms, run, window_relative_rms, Channel, Experiment,
    ResponsePair,
};
pub use fit::{uncertain_parameters, LocalOptimum, Stage};
pub use levenberg_marquardt::{
    levenberg_marquardt, Bounds, Iteration, LmError, LmSettings, LmSolution, Residuals, Scaling,
    Termination,
};
pub use multistart::{
    fit, start_design, Fit, FitSettings, FittedParameter, Identifiability, Progress,
    IDENTIFIABILITY_COST_RISE,
};
pub use parallel::{parallel_map, parallel_map_with_progress};
pub use replay::{
    compare, compared_responses, crash_responses, integrator_at, replay_experiment,
    replay_integrator, settled_replay, Comparison, CHEST_FILTER,
};
pub use responses::{Responses, ResponsesProblem};
pub use responses_csv::ResponsesFileProblem;
pub use robustness::{
    robustness, robustness_scenarios, scale_occupant, OccupantScaling, RobustnessRow, Scenario,
    PERCENTILES, ROBUSTNESS_PULSES,
};
pub use sensitivity::{
    kind_name, sensitivity, Sensitivity, SensitivityRow, SensitivitySettings, Variation,
};
