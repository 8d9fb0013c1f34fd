//! The 15-state control-oriented floating-turbine model of the paper (Homer & Nagamune type,
//! the paper's ref. 42), as reconstructed in docs/controller.md §2.3, with small angles.
//!
//! States `X = [x, y, z, th_x, th_y, th_z, dx, dy, dz, dth_x, dth_y, dth_z, w_r, w_g, dtheta]`:
//! the CG translation from its neutral position, ZYX Euler angles, their rates, rotor and
//! generator speeds and the shaft twist. Equations:
//!
//! ```text
//! (M_RB + A) [p''; w'] = sum [F; M]                       (6 DOF; T(Theta) = I, no w x Iw)
//! J_r w_r' = Q_a - K_d dtheta - C_d (w_r - w_g/N)
//! J_g w_g' = (K_d dtheta + C_d (w_r - w_g/N))/N - tau_g,  tau_g = P/(eta_g w_g)
//! dtheta'  = w_r - w_g/N
//! ```
//!
//! Forces: gravity at the CG; segment-wise buoyancy of the four columns (base, upper and
//! still-water segments) with the free surface at z = 0; transverse Morison drag per segment and
//! axial drag on the three heave plates; constant strip-theory added mass; 3-D quasi-static
//! catenary mooring at the three fairleads (horizontal and vertical tensions for the actual
//! fairlead-anchor span); thrust `0.5 rho A Ct |V_rel|^2 n` at the hub with its moment, and the
//! rotor torque `0.5 rho A V_perp^3 Cp / w_r`. Calm water (no waves), as in the paper's study.
//!
//! Parameters (docs/controller.md §2.4): M = 14,072,718 kg, CG 9.889 m below the still-water line,
//! Ixx 1.1323e10, Iyy 1.1308e10, Izz 1.2284e10 kg m^2, OC4 drag coefficients, Ca 0.63/0.41 and
//! 0.67 on the heave plates, J_r = 38,677,041 kg m^2 (so that J_r + N^2 J_g equals the plant's
//! 43.70e6), J_g = 534.116, K_d = 8.676e8 N m/rad, C_d = 6.215e6 N m s/rad, the plant's mooring
//! line length (920 m).

use crate::prediction::{PredictionModel, StateLayout, TurbineData};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use plant_model::TurbineType;
use plant_model::mooring::CatenaryLine;
use plant_model::turbine_type::GRAVITY as G;

#[derive(Debug, Clone, Copy)]
struct Segment {
    centre: Vector3<f64>,
    length: f64,
    /// Submerged length at rest (added mass).
    wet_length: f64,
    area: f64,
    diameter: f64,
    cd: f64,
    heave_plate: bool,
}

/// The 15-state model.
#[derive(Debug, Clone)]
pub struct Floating15 {
    data: TurbineData,
    segments: Vec<Segment>,
    mass: f64,
    inv_mass: Matrix6<f64>,
    fairleads: Vec<Vector3<f64>>,
    anchors: Vec<Vector3<f64>>,
    hub: Vector3<f64>,
    j_r: f64,
    j_g: f64,
    k_d: f64,
    c_d: f64,
    /// Water density [kg/m^3].
    rho_w: f64,
    /// Depth of the centre of gravity below the still-water line [m].
    cg_depth: f64,
    /// Axial drag coefficient of the heave plates [-].
    plate_axial_cd: f64,
}

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

impl Floating15 {
    /// Builds the model around the plant's turbine data (rotor, table, mooring line length).
    pub fn new(data: TurbineData) -> Self {
        let turbine = TurbineType::nrel_5mw_oc4();
        let hull = &turbine.platform.hull;
        let drivetrain = &turbine.drivetrain;
        let rho_w = hull.water_density;
        let cg_depth = hull.cg_depth;
        let mass = hull.mass;
        let mut segments = Vec::new();
        let mut m_add = Matrix6::<f64>::zeros();
        let mut add = |s: &Segment, ca: f64, m_axial: f64| {
            let m_perp = ca * rho_w * s.area * s.wet_length;
            let ms = Matrix3::from_diagonal(&Vector3::new(m_perp, m_perp, m_axial));
            let mut h = nalgebra::Matrix3x6::<f64>::zeros();
            h.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&Matrix3::identity());
            h.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-skew(&s.centre)));
            m_add += h.transpose() * ms * h;
        };
        let (plate, base, upper, main) = (
            &hull.heave_plate,
            &hull.base_column,
            &hull.upper_column,
            &hull.main_column,
        );
        let plate_mass = hull.heave_plate_added_mass_coefficient
            * rho_w
            * (2.0 / 3.0)
            * std::f64::consts::PI
            * (0.5 * plate.diameter).powi(3);
        let ca = hull.added_mass_coefficient;
        for [cx, cy] in hull.offset_columns.iter().copied() {
            let a = Segment {
                centre: Vector3::new(cx, cy, plate.centre_z),
                length: plate.length,
                wet_length: plate.length,
                area: plate.area,
                diameter: plate.diameter,
                cd: plate.drag_coefficient,
                heave_plate: true,
            };
            let b = Segment {
                centre: Vector3::new(cx, cy, base.centre_z),
                length: base.length,
                wet_length: base.length,
                area: base.area,
                diameter: base.diameter,
                cd: base.drag_coefficient,
                heave_plate: false,
            };
            // The still-water segment runs on through the freeboard of the upper columns, so a
            // tilted platform gains buoyancy on its low side.
            let c = Segment {
                centre: Vector3::new(cx, cy, 0.5 * (cg_depth + hull.upper_freeboard)),
                length: cg_depth + hull.upper_freeboard,
                wet_length: cg_depth,
                area: upper.area,
                diameter: upper.diameter,
                cd: upper.drag_coefficient,
                heave_plate: false,
            };
            add(&a, ca, plate_mass);
            add(&b, ca, 0.0);
            add(&c, ca, 0.0);
            segments.extend([a, b, c]);
        }
        for (z, l, wet) in [
            (plate.centre_z, plate.length, plate.length),
            (base.centre_z, base.length, base.length),
            (
                0.5 * (cg_depth + hull.main_freeboard),
                cg_depth + hull.main_freeboard,
                cg_depth,
            ),
        ] {
            let s = Segment {
                centre: Vector3::new(0.0, 0.0, z),
                length: l,
                wet_length: wet,
                area: main.area,
                diameter: main.diameter,
                cd: main.drag_coefficient,
                heave_plate: false,
            };
            add(&s, hull.main_added_mass_coefficient, 0.0);
            segments.push(s);
        }
        let mut m_rb = Matrix6::<f64>::zeros();
        m_rb[(0, 0)] = mass;
        m_rb[(1, 1)] = mass;
        m_rb[(2, 2)] = mass;
        m_rb[(3, 3)] = hull.inertia[0];
        m_rb[(4, 4)] = hull.inertia[1];
        m_rb[(5, 5)] = hull.inertia[2];
        m_rb[(3, 5)] = hull.inertia_xz;
        m_rb[(5, 3)] = hull.inertia_xz;
        let inv_mass = (m_rb + m_add)
            .try_inverse()
            .expect("mass matrix is positive definite");
        let point = |p: &[f64; 3]| Vector3::new(p[0], p[1], p[2]);
        Self {
            data,
            segments,
            mass,
            inv_mass,
            fairleads: hull.fairleads.iter().map(point).collect(),
            anchors: hull.anchors.iter().map(point).collect(),
            hub: point(&hull.hub),
            j_r: drivetrain.rotor_inertia,
            j_g: drivetrain.generator_inertia,
            k_d: drivetrain.shaft_stiffness,
            c_d: drivetrain.shaft_damping,
            rho_w,
            cg_depth,
            plate_axial_cd: hull.heave_plate_axial_drag,
        }
    }

    fn rotation(th: &Vector3<f64>) -> Matrix3<f64> {
        let (sx, cx) = th.x.sin_cos();
        let (sy, cy) = th.y.sin_cos();
        let (sz, cz) = th.z.sin_cos();
        let rz = Matrix3::new(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
        let ry = Matrix3::new(cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx);
        rz * ry * rx
    }
}

impl PredictionModel for Floating15 {
    fn nx(&self) -> usize {
        15
    }

    fn layout(&self) -> StateLayout {
        StateLayout {
            x: 0,
            y: 1,
            vx: 6,
            vy: 7,
            rotor_speed: 12,
            generator_speed: Some(13),
        }
    }

    fn gearbox_ratio(&self) -> f64 {
        self.data.params.rotor.gearbox_ratio
    }

    fn derivative(&self, s: &[f64], u: [f64; 2], v: f64, power: f64, dx: &mut [f64]) {
        let pos = Vector3::new(s[0], s[1], s[2] - self.cg_depth);
        let th = Vector3::new(s[3], s[4], s[5]);
        let vel = Vector3::new(s[6], s[7], s[8]);
        let omega = Vector3::new(s[9], s[10], s[11]);
        let (w_r, w_g, twist) = (s[12], s[13], s[14]);
        let r = Self::rotation(&th);
        let e_z = r * Vector3::z();
        let mut force = Vector3::new(0.0, 0.0, -self.mass * G);
        let mut moment = Vector3::zeros();
        // Buoyancy and drag, segment by segment.
        for seg in &self.segments {
            let arm_c = r * seg.centre;
            let bottom = pos + r * (seg.centre - Vector3::new(0.0, 0.0, 0.5 * seg.length));
            let sub = if e_z.z > 1e-6 {
                (-bottom.z / e_z.z).clamp(0.0, seg.length)
            } else {
                0.0
            };
            if sub <= 0.0 {
                continue;
            }
            let at = bottom + e_z * (0.5 * sub);
            let fb = Vector3::new(0.0, 0.0, self.rho_w * G * seg.area * sub);
            force += fb;
            moment += (at - pos).cross(&fb);
            let vs = vel + omega.cross(&arm_c);
            let v_ax = vs.dot(&e_z);
            let v_perp = vs - e_z * v_ax;
            let mut fd = -0.5 * self.rho_w * seg.cd * seg.diameter * sub * v_perp.norm() * v_perp;
            if seg.heave_plate {
                fd += -0.5 * self.rho_w * self.plate_axial_cd * seg.area * v_ax.abs() * v_ax * e_z;
            }
            force += fd;
            moment += arm_c.cross(&fd);
        }
        // Linear damper of the plant (FOWFSim-Dyn), on the horizontal translation.
        let c_lin = self.data.params.platform.linear_damping;
        let f_lin = Vector3::new(-c_lin * vel.x, -c_lin * vel.y, 0.0);
        force += f_lin;
        // Mooring, 3-D quasi-static.
        let mp = &self.data.params.mooring;
        for (fl, an) in self.fairleads.iter().zip(&self.anchors) {
            let arm = r * fl;
            let pf = pos + arm;
            let dxy = Vector3::new(pf.x - an.x, pf.y - an.y, 0.0);
            let span = pf.z - an.z;
            let line = CatenaryLine {
                length: mp.line_length,
                w: mp.weight_per_length,
                ea: mp.axial_stiffness,
                cb: mp.seabed_friction,
                h: span,
            };
            let xh = dxy.norm();
            let (hh, vv) = line.tensions(xh);
            let f = -hh * dxy / xh.max(1e-9) - Vector3::new(0.0, 0.0, vv);
            force += f;
            moment += arm.cross(&f);
        }
        // Rotor at the hub.
        let arm_h = r * self.hub;
        let v_hub = vel + omega.cross(&arm_h);
        let (sin, cos) = self.data.wind_direction.sin_cos();
        let v_rel = Vector3::new(v * cos, v * sin, 0.0) - v_hub;
        let n = r * Vector3::new(u[1].cos(), u[1].sin(), 0.0);
        let rotor = &self.data.params.rotor;
        let half_rho_a = 0.5 * rotor.air_density * rotor.area();
        let v_perp = v_rel.dot(&n).max(0.1);
        let wr = w_r.max(1e-3);
        let c = self
            .data
            .table
            .lookup(wr * 0.5 * rotor.diameter / v_perp, u[0]);
        let thrust = half_rho_a * c.ct * v_rel.norm_squared() * n;
        force += thrust;
        moment += arm_h.cross(&thrust);
        let q_a = half_rho_a * v_perp.powi(3) * c.cp / wr;
        // 6-DOF accelerations (moments in body axes).
        let m_body = r.transpose() * moment;
        let rhs = Vector6::new(force.x, force.y, force.z, m_body.x, m_body.y, m_body.z);
        let acc = self.inv_mass * rhs;
        let nn = rotor.gearbox_ratio;
        let tau_g = power / (rotor.generator_efficiency * w_g.max(1e-2));
        let shaft = self.k_d * twist + self.c_d * (w_r - w_g / nn);
        for i in 0..6 {
            dx[i] = s[6 + i];
            dx[6 + i] = acc[i];
        }
        dx[12] = (q_a - shaft) / self.j_r;
        dx[13] = (shaft / nn - tau_g) / self.j_g;
        dx[14] = w_r - w_g / nn;
    }

    fn rest_state(
        &self,
        x: f64,
        y: f64,
        rotor_speed: f64,
        _u: [f64; 2],
        _v: f64,
        power: f64,
    ) -> Vec<f64> {
        let nn = self.gearbox_ratio();
        let tau = power / (self.data.params.rotor.generator_efficiency * nn * rotor_speed);
        let mut s = vec![0.0; 15];
        s[0] = x;
        s[1] = y;
        s[4] = 0.05;
        s[12] = rotor_speed;
        s[13] = nn * rotor_speed;
        s[14] = nn * tau / self.k_d;
        s
    }

    fn static_unknowns(&self) -> Vec<usize> {
        vec![0, 2, 3, 4, 5, 14]
    }

    fn balance_rows(&self) -> Vec<usize> {
        vec![6, 7, 8, 9, 10, 11, 12, 13]
    }

    fn clone_box(&self) -> Box<dyn PredictionModel> {
        Box::new(self.clone())
    }

    fn name(&self) -> &'static str {
        "floating15"
    }

    fn set_wind_direction(&mut self, direction: f64) {
        self.data.wind_direction = direction;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trim::trim;
    use plant_model::aero::CpCtTable;
    use plant_model::farm::FarmParams;
    use std::sync::Arc;

    const WR: f64 = 1173.7 / 97.0 * std::f64::consts::TAU / 60.0;

    fn model() -> Floating15 {
        Floating15::new(
            TurbineData::new(FarmParams::default(), Arc::new(CpCtTable::fowfsim())).unwrap(),
        )
    }

    #[test]
    fn displaced_volume_matches_oc4() {
        let m = model();
        let v: f64 = m.segments.iter().map(|s| s.area * s.wet_length).sum();
        assert!((v - 13_911.0).abs() < 5.0, "{v}");
    }

    #[test]
    fn trim_at_rated_is_close_to_the_plant_model() {
        let m = model();
        let op = trim(&m, 0.0, WR, 14.0, 5.0e6).unwrap();
        // Same thrust law as the plant: pitch and surge near the reduced model's -7.36 deg / 87.5 m.
        assert!(
            (op.inputs[0].to_degrees() + 7.36).abs() < 0.5,
            "{}",
            op.inputs[0].to_degrees()
        );
        assert!((op.state[0] - 87.5).abs() < 5.0, "x {}", op.state[0]);
        // The platform pitches back a few degrees under rated thrust (OC4: about 4-6 deg).
        let pitch = op.state[4].to_degrees();
        assert!((1.0..10.0).contains(&pitch), "platform pitch {pitch}");
        assert!(op.state[2].abs() < 2.0, "heave {}", op.state[2]);
        let op72 = trim(&m, 72.0, WR, 14.0, 5.0e6).unwrap();
        // The 3-D model needs less yaw than the plant-consistent model's 10.18 deg (its mooring
        // sees the tilted, heaved fairleads): a model mismatch the estimator has to absorb.
        assert!(
            (op72.inputs[1].to_degrees() - 10.2).abs() < 3.0,
            "yaw {}",
            op72.inputs[1].to_degrees()
        );
    }
}
