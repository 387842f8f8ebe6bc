//! The chest's accelerometer axes that the injury criteria filter before forming the resultant
//! (SAE J211): forward and vertical in every model, lateral as well in a spatial one that
//! declares it (roles `chest_acceleration`, `chest_lateral_acceleration`,
//! `chest_vertical_acceleration`).

/// One value per chest axis, in the model's axes (x forward, y to the left, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct ChestAxes<T> {
    pub forward: T,
    /// `None` for a planar model, or a spatial one that declares no lateral axis.
    pub lateral: Option<T>,
    pub vertical: T,
}

impl<T> ChestAxes<T> {
    /// The axes present, forward, lateral, vertical.
    pub fn iter(&self) -> impl Iterator<Item = &T> {
        std::iter::once(&self.forward)
            .chain(self.lateral.as_ref())
            .chain(std::iter::once(&self.vertical))
    }

    /// Each axis through `f`, or its first error.
    pub fn try_map<U, E>(&self, mut f: impl FnMut(&T) -> Result<U, E>) -> Result<ChestAxes<U>, E> {
        Ok(ChestAxes {
            forward: f(&self.forward)?,
            lateral: self.lateral.as_ref().map(&mut f).transpose()?,
            vertical: f(&self.vertical)?,
        })
    }
}

impl ChestAxes<Vec<f64>> {
    /// The resultant sqrt(x^2 + y^2 + z^2) at every sample (y where present).
    pub fn resultant(&self) -> Vec<f64> {
        (0..self.forward.len())
            .map(|k| self.iter().map(|a| a[k] * a[k]).sum::<f64>().sqrt())
            .collect()
    }
}
