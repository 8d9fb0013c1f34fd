//! The fallback when a QP is not solved: follow the last plan for `fallback_hold` samples, then
//! the target trim's pitch with rotor-speed feedback and the yaw held.

use nalgebra::DVector;

use super::TurbineController;

impl TurbineController {
    pub(super) fn follow_plan(&mut self) -> [f64; 2] {
        if self.plan_index < self.plan.len().min(self.params.fallback_hold.max(1) + 1) {
            let c = self.plan[self.plan_index];
            self.plan_index += 1;
            c
        } else {
            [self.last.pitch, self.last.yaw]
        }
    }

    pub(super) fn follow_plan_or_trim(&mut self, post: &DVector<f64>, nx: usize) -> [f64; 2] {
        if self.plan_index < self.plan.len().min(self.params.fallback_hold + 1) {
            let c = self.plan[self.plan_index];
            self.plan_index += 1;
            return c;
        }
        // Safe trim input: the target trim's pitch with rotor-speed feedback, yaw held.
        let op = &self.schedule[self.active].op;
        let l = self.model.layout();
        let dw = post[l.rotor_speed.min(nx - 1)];
        [op.inputs[0] - 0.5 * dw, self.last.yaw]
    }
}
