//! A model with its parameter values ([`System`], immutable during a run) and the scratch
//! buffers for computing with it ([`Workspace`]).

use occupant_generated::{Model, ModelInfo};

use crate::error::{ensure_len, Error, Result};

/// A generated model with one set of parameter values, in the order and units of
/// [`ModelInfo::parameters`].
#[derive(Clone)]
pub struct System<'a> {
    model: &'a (dyn Model + Sync),
    params: Vec<f64>,
}

impl<'a> System<'a> {
    /// The model with every parameter at its spec default.
    pub fn new(model: &'a (dyn Model + Sync)) -> Self {
        let params = model.info().parameters.iter().map(|p| p.default).collect();
        Self { model, params }
    }

    /// The same system with parameter `name` set to `value` (in the parameter's unit).
    /// Fails on an unknown name or a non-finite value.
    pub fn with_param(mut self, name: &str, value: f64) -> Result<Self> {
        let info = self.info();
        let Some(index) = info.parameters.iter().position(|p| p.name == name) else {
            return Err(Error::UnknownName {
                model: info.name,
                what: "parameter",
                name: name.to_owned(),
                known: info.parameters.iter().map(|p| p.name).collect(),
            });
        };
        if !value.is_finite() {
            return Err(Error::NonFinite {
                what: format!("parameter `{name}` of model `{}`", info.name),
                value,
            });
        }
        self.params[index] = value;
        Ok(self)
    }

    /// The same system with all parameter values `params` (in the order and units of
    /// [`ModelInfo::parameters`]). Fails on a wrong count or a non-finite value.
    pub fn with_params(mut self, params: &[f64]) -> Result<Self> {
        let info = self.info();
        ensure_len("parameters", info.np(), params.len())?;
        if let Some(i) = params.iter().position(|p| !p.is_finite()) {
            return Err(Error::NonFinite {
                what: format!(
                    "parameter `{}` of model `{}`",
                    info.parameters[i].name, info.name
                ),
                value: params[i],
            });
        }
        self.params.copy_from_slice(params);
        Ok(self)
    }

    /// The generated equations.
    pub fn model(&self) -> &'a (dyn Model + Sync) {
        self.model
    }

    /// Dimensions and names of the model.
    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    /// Parameter values, in the order of [`ModelInfo::parameters`].
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The spec's initial positions q0 (m or rad) and velocities qd0 (m/s or rad/s).
    pub fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let coordinates = self.info().coordinates;
        (
            coordinates.iter().map(|c| c.initial_position).collect(),
            coordinates.iter().map(|c| c.initial_velocity).collect(),
        )
    }
}

/// Scratch buffers for the algorithms on one model, sized from its [`ModelInfo`] and reused
/// across calls so that hot paths do not allocate. All matrices are row-major.
pub struct Workspace {
    pub(crate) nq: usize,
    pub(crate) nu: usize,
    /// M(q), nq x nq, overwritten in place by its factor L^T D L (lower triangle).
    pub(crate) mass: Vec<f64>,
    /// f = k + Q_nc, nq.
    pub(crate) force: Vec<f64>,
    /// df/dq, nq x nq.
    pub(crate) df_dq: Vec<f64>,
    /// df/dqd, nq x nq.
    pub(crate) df_dqd: Vec<f64>,
    /// df/du, nq x nu.
    pub(crate) df_du: Vec<f64>,
    /// d(M a)/dq at a = qdd, nq x nq.
    pub(crate) dma_dq: Vec<f64>,
    /// qdd at the linearization point, nq.
    pub(crate) qdd: Vec<f64>,
    /// [df/dq - d(M qdd)/dq, df/dqd, df/du] row by row, nq x (2 nq + nu); solved in place.
    pub(crate) rhs: Vec<f64>,
}

impl Workspace {
    /// Buffers for a model with `info`'s dimensions.
    pub fn new(info: &ModelInfo) -> Self {
        let (nq, nu) = (info.nq(), info.nu());
        Self {
            nq,
            nu,
            mass: vec![0.0; nq * nq],
            force: vec![0.0; nq],
            df_dq: vec![0.0; nq * nq],
            df_dqd: vec![0.0; nq * nq],
            df_du: vec![0.0; nq * nu],
            dma_dq: vec![0.0; nq * nq],
            qdd: vec![0.0; nq],
            rhs: vec![0.0; nq * (2 * nq + nu)],
        }
    }
}
