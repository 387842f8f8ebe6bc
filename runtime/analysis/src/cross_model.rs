//! An estimator designed on one model that reads the crash of another: the planar design
//! model's estimator, or the spatial design model's, in the spatial reference model's crash
//! (the multi-fidelity comparison of oblique crashes).
//!
//! What the two models share is what their roles name, so the bridge goes by roles:
//!
//! - **Inputs.** The observer's model reads the plant's belt force and crash pulse
//!   (`belt_force`, `crash_pulse`). A model without `pulse_angle` is driven along its field's
//!   fixed direction, the vehicle's x axis: it reads the pulse's forward component
//!   w cos(angle), what a car's longitudinal accelerometer measures. A model with the role is
//!   driven along its own angle, which the caller sets (a car with a two-axis sensor knows the
//!   direction).
//! - **Measurements.** The car's sensor reads the belt displacement relative to its reading at
//!   the start; the observer's model expects its own absolute output. Each measured output is
//!   shifted by the observer model's settled value minus the plant's: y_model = y_plant -
//!   y_plant(settled) + y_model(settled).
//! - **The estimate** starts from the observer model's own settled state (with the initial
//!   error of the options, [`initial_estimate`](crate::estimation::initial_estimate)): the car
//!   does not know the occupant's state, only its model's.

use occupant_runtime::{Error, Result, System};

use crate::crash::Settling;
use crate::estimation::Observer;
use crate::roles::{self, MissingRole, Role};

/// How the observer model's inputs and measurements follow from the plant's (see the module
/// documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    /// For each input of the observer's model: the plant's input it reads and its factor.
    pub inputs: Vec<(usize, f64)>,
    /// The plant's outputs the observer measures (the belt displacement), in the order of its
    /// model's.
    pub measured: Vec<usize>,
    /// For each measured output: added to the plant's reading.
    pub offsets: Vec<f64>,
}

impl Bridge {
    /// The bridge from `plant` (settled as `plant_settled`) to `model` (settled as
    /// `model_settled`), for the outputs the estimators measure
    /// ([`linear_channels`](roles::linear_channels)' `y`: the belt displacement). Fails when
    /// either model lacks a role the bridge reads.
    pub fn new(
        plant: &System,
        plant_settled: &Settling,
        model: &System,
        model_settled: &Settling,
    ) -> std::result::Result<Self, MissingRole> {
        const ANALYSIS: &str = "an estimator designed on another model";
        let (pi, mi) = (plant.info(), model.info());
        let forward = roles::index(pi, Role::PulseAngle, ANALYSIS)
            .ok()
            .map_or(1.0, |a| plant.params()[a].cos());
        let pulse_factor = match roles::index(mi, Role::PulseAngle, ANALYSIS) {
            Ok(_) => 1.0,
            Err(_) => forward,
        };
        let mut inputs = vec![(0, 0.0); mi.nu()];
        for (role, factor) in [(Role::BeltForce, 1.0), (Role::CrashPulse, pulse_factor)] {
            inputs[roles::index(mi, role, ANALYSIS)?] = (roles::index(pi, role, ANALYSIS)?, factor);
        }
        let measured = roles::linear_channels(pi, ANALYSIS)?.y;
        let model_measured = roles::linear_channels(mi, ANALYSIS)?.y;
        let (plant_y, model_y) = (
            settled_outputs(plant, plant_settled),
            settled_outputs(model, model_settled),
        );
        let offsets = measured
            .iter()
            .zip(&model_measured)
            .map(|(&i, &j)| model_y[j] - plant_y[i])
            .collect();
        Ok(Self {
            inputs,
            measured,
            offsets,
        })
    }
}

/// Every output of `system` at the settled state (at rest: qdd = 0, the settled belt force,
/// no pulse).
fn settled_outputs(system: &System, settled: &Settling) -> Vec<f64> {
    let info = system.info();
    let mut u = vec![0.0; info.nu()];
    if let Ok(i) = roles::index(info, Role::BeltForce, "") {
        u[i] = settled.belt_force;
    }
    let mut y = vec![0.0; info.ny()];
    system.model().outputs(
        system.params(),
        &settled.q,
        &settled.qd,
        &vec![0.0; info.nq()],
        &u,
        &mut y,
    );
    y
}

/// An [`Observer`] of one model reading the plant of another through a [`Bridge`]: it takes
/// the plant's inputs and measurements and hands the observer its model's.
pub struct BridgedObserver<'o> {
    observer: &'o mut dyn Observer,
    bridge: &'o Bridge,
    inputs: Vec<f64>,
    y: Vec<f64>,
}

impl<'o> BridgedObserver<'o> {
    /// `observer` (of the bridge's model) behind `bridge`.
    pub fn new(observer: &'o mut dyn Observer, bridge: &'o Bridge) -> Self {
        Self {
            inputs: vec![0.0; bridge.inputs.len()],
            y: vec![0.0; bridge.measured.len()],
            observer,
            bridge,
        }
    }

    fn map_inputs(&mut self, plant: &[f64]) -> Result<()> {
        for (u, &(i, factor)) in self.inputs.iter_mut().zip(&self.bridge.inputs) {
            *u = factor
                * *plant.get(i).ok_or(Error::Dimension {
                    what: "plant inputs",
                    expected: i + 1,
                    actual: plant.len(),
                })?;
        }
        Ok(())
    }
}

impl Observer for BridgedObserver<'_> {
    fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        self.map_inputs(inputs)?;
        self.observer.estimate(t, &self.inputs, outputs)
    }

    /// `y` is the plant's measured outputs, in the order of the bridge's `measured`.
    fn update(&mut self, t: f64, inputs: &[f64], y: &[f64]) -> Result<()> {
        self.map_inputs(inputs)?;
        for ((m, &v), &offset) in self.y.iter_mut().zip(y).zip(&self.bridge.offsets) {
            *m = v + offset;
        }
        self.observer.update(t, &self.inputs, &self.y)
    }
}
