//! Steady-state Kalman filter on the discrete linear model, augmented with constant disturbance
//! states acting on the surge, sway and rotor accelerations.
//!
//! `x+ = A x + B u + E v + B_d d`, `d+ = d`, `y = H x` (the plant measures surge, sway, their rates
//! and the rotor speed). The disturbance states absorb the mismatch between the linear prediction
//! model and the plant (wakes, nonlinearity, other operating points), which makes the MPC
//! tracking offset-free; they also supply any state the plant does not measure.

use crate::ControlError;
use crate::linear::{DiscreteModel, dare};
use crate::prediction::StateLayout;
use nalgebra::{DMatrix, DVector};

/// Number of disturbance states.
pub const DISTURBANCES: usize = 3;

/// The filter.
#[derive(Debug, Clone)]
pub struct Estimator {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    e: DVector<f64>,
    h: DMatrix<f64>,
    gain: DMatrix<f64>,
    prior: DVector<f64>,
    nx: usize,
}

/// Indices of the measured states, in measurement order.
pub fn measured_states(l: &StateLayout) -> Vec<usize> {
    vec![l.x, l.y, l.vx, l.vy, l.rotor_speed]
}

impl Estimator {
    /// Builds the filter for a discrete model.
    ///
    /// # Errors
    /// The Riccati equation has no stabilising solution.
    pub fn new(m: &DiscreteModel, layout: &StateLayout, ts: f64) -> Result<Self, ControlError> {
        let nx = m.a.nrows();
        let na = nx + DISTURBANCES;
        let mut a = DMatrix::zeros(na, na);
        a.view_mut((0, 0), (nx, nx)).copy_from(&m.a);
        for (k, row) in [layout.vx, layout.vy, layout.rotor_speed]
            .into_iter()
            .enumerate()
        {
            // A constant acceleration bias d acts over the step like ts * d on the rate.
            a[(row, nx + k)] = ts;
            a[(nx + k, nx + k)] = 1.0;
        }
        let mut b = DMatrix::zeros(na, 2);
        b.view_mut((0, 0), (nx, 2)).copy_from(&m.b);
        let mut e = DVector::zeros(na);
        e.rows_mut(0, nx).copy_from(&m.e);
        let meas = measured_states(layout);
        let mut h = DMatrix::zeros(meas.len(), na);
        for (i, s) in meas.iter().enumerate() {
            h[(i, *s)] = 1.0;
        }
        // Process noise: small on the model states, larger on the disturbance random walks so
        // biases are learnt within tens of seconds; measurement noise at sensor-like levels.
        let mut qn = DMatrix::<f64>::identity(na, na) * 1e-8;
        qn[(layout.vx, layout.vx)] = 1e-6;
        qn[(layout.vy, layout.vy)] = 1e-6;
        qn[(layout.rotor_speed, layout.rotor_speed)] = 1e-6;
        for k in 0..DISTURBANCES {
            qn[(nx + k, nx + k)] = if k == 2 { 1e-6 } else { 1e-7 };
        }
        let rn = DMatrix::from_diagonal(&DVector::from_vec(vec![1e-2, 1e-2, 1e-4, 1e-4, 1e-5]));
        let (p, _) = dare(&a.transpose(), &h.transpose(), &qn, &rn)?;
        let s = &h * &p * h.transpose() + &rn;
        let gain = &p
            * h.transpose()
            * s.try_inverse().ok_or_else(|| {
                ControlError::Numerical("Kalman: singular innovation covariance".into())
            })?;
        Ok(Self {
            a,
            b,
            e,
            h,
            gain,
            prior: DVector::zeros(na),
            nx,
        })
    }

    /// Number of model states.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Measurement update with the measured deviations `y` (order of [`measured_states`]);
    /// returns the posterior `[x; d]`.
    pub fn correct(&mut self, y: &DVector<f64>) -> DVector<f64> {
        let innovation = y - &self.h * &self.prior;
        &self.prior + &self.gain * innovation
    }

    /// Time update from the posterior with the applied input and wind deviations.
    pub fn predict(&mut self, posterior: &DVector<f64>, u: [f64; 2], v: f64) {
        self.prior = self.propagate(posterior, u, v);
    }

    /// The state one sample after `x` under input `u` and wind `v` (deviations), without
    /// changing the filter.
    pub fn propagate(&self, x: &DVector<f64>, u: [f64; 2], v: f64) -> DVector<f64> {
        &self.a * x + &self.b * DVector::from_vec(vec![u[0], u[1]]) + &self.e * v
    }

    /// Overwrites the prior (schedule switch, initialisation).
    pub fn set_prior(&mut self, x: DVector<f64>) {
        self.prior = x;
    }

    /// The prior `[x; d]`.
    pub fn prior(&self) -> &DVector<f64> {
        &self.prior
    }
}
