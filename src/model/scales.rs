//! The model's scales: the displacement every tolerance is relative to, the largest length it
//! holds, and its fastest frequency.

use super::{MeshStiffness, Model};

impl Model {
    /// The problem's own displacement scale, what every tolerance is relative to: the largest
    /// static deflection under the mean and harmonic forces (over K/I) and the transmission
    /// error's amplitude, the sizes the forcing gives the motion. A clearance or breakpoint
    /// enters only where nothing forces the model (free motion from a state): one the motion
    /// never reaches must not loosen a tolerance (b- = 1e10 made Newton accept 0.4906 for
    /// 0.4930). Homogeneous of degree one in (d, b, forces), so tolerances taken relative to it
    /// make every answer scale with the problem; a criterion measured on a state adds the
    /// state's own size ([`crate::periodic::Scales`]).
    pub fn displacement_scale(&self) -> f64 {
        let forced = self.forced_scale();
        if forced > 0.0 && forced.is_finite() {
            return forced;
        }
        // Unforced: the nearest breakpoint, where the free motion changes.
        let nearest =
            self.restoring_function().knots.iter().map(|k| k.abs()).filter(|k| *k > 0.0).fold(f64::INFINITY, f64::min);
        if nearest.is_finite() {
            nearest
        } else {
            1.0
        }
    }

    /// The largest length the model holds: the clearances, the stage breakpoints and the
    /// static deflections. Bounds a motion may reach without growing without bound
    /// (the growth test, `growth::Growth`) and spans what a view of fs shows; never a tolerance's unit.
    pub fn reach_scale(&self) -> f64 {
        let scale = self.breakpoint_reach().max(self.displacement_scale());
        if scale > 0.0 && scale.is_finite() {
            scale
        } else {
            1.0
        }
    }

    /// The sizes the forcing gives the motion: the static deflections under the mean force and
    /// the harmonics' amplitudes summed (over K/I), and the transmission error's amplitudes
    /// summed; 0 where nothing forces the model.
    pub(crate) fn forced_scale(&self) -> f64 {
        let k = self.stiffness_per_inertia();
        let forcing: f64 = self.harmonics.iter().map(|h| h.amplitude.abs()).sum();
        let error: f64 = self.transmission_error.iter().map(|e| e.amplitude.abs()).sum();
        [self.mean_force.abs() / k, forcing / k, error].iter().fold(0.0f64, |a, &b| a.max(b))
    }

    /// The farthest breakpoint of fs: the larger clearance or the furthest stage.
    pub(crate) fn breakpoint_reach(&self) -> f64 {
        let stages = self.stages.iter().map(|s| s.at).fold(0.0, f64::max);
        self.drive_clearance.max(self.back_clearance).max(stages)
    }

    /// The highest angular frequency in the problem, to size search and sampling steps: the
    /// stiffest stage, the excitation, the mesh and its harmonics, the damping rate.
    pub fn fastest_frequency(&self) -> f64 {
        let fs = self.restoring_function();
        let steepest = fs.slopes.iter().copied().fold(0.0, f64::max);
        let natural = (self.stiffness_per_inertia() * steepest * self.mesh.maximum()).sqrt();
        let excitation = self.harmonics.iter().map(|h| h.order).max().unwrap_or(1) as f64 * self.omega;
        let mesh_orders = match &self.mesh {
            MeshStiffness::Fourier(terms) => terms.iter().map(|t| t.order).max().unwrap_or(0),
            MeshStiffness::Rectangular { .. } => 1,
            MeshStiffness::Constant => 0,
        };
        let te_orders = self.transmission_error.iter().map(|t| t.order).max().unwrap_or(0);
        let mesh = mesh_orders.max(te_orders) as f64 * self.mesh_frequency();
        // At least w > 0: no floor of its own, so a model scaled in time keeps its step sizes.
        natural.max(excitation).max(mesh).max(self.damping_per_inertia()).max(f64::MIN_POSITIVE)
    }
}
