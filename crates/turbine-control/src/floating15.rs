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
use plant_model::mooring::CatenaryLine;

const RHO_W: f64 = 1025.0;
const G: f64 = 9.81;
const CG_DEPTH: f64 = 9.889;
/// Freeboard of the OC4 offset (upper) columns above the still-water line [m].
const UPPER_FREEBOARD: f64 = 12.0;
/// Freeboard of the OC4 main column [m].
const MAIN_FREEBOARD: f64 = 10.0;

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
}

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

impl Floating15 {
    /// Builds the model around the plant's turbine data (rotor, table, mooring line length).
    pub fn new(data: TurbineData) -> Self {
        let mass = 14_072_718.0;
        let offset = [(-28.87, 0.0), (14.43, -25.0), (14.43, 25.0)];
        let mut segments = Vec::new();
        let mut m_add = Matrix6::<f64>::zeros();
        let mut add = |s: &Segment, ca: f64, m_axial: f64| {
            let m_perp = ca * RHO_W * s.area * s.wet_length;
            let ms = Matrix3::from_diagonal(&Vector3::new(m_perp, m_perp, m_axial));
            let mut h = nalgebra::Matrix3x6::<f64>::zeros();
            h.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&Matrix3::identity());
            h.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-skew(&s.centre)));
            m_add += h.transpose() * ms * h;
        };
        let plate_mass = 0.67 * RHO_W * (2.0 / 3.0) * std::f64::consts::PI * 12f64.powi(3);
        for (cx, cy) in offset {
            let a = Segment {
                centre: Vector3::new(cx, cy, -7.11),
                length: 6.0,
                wet_length: 6.0,
                area: 452.39,
                diameter: 24.0,
                cd: 0.68,
                heave_plate: true,
            };
            let b = Segment {
                centre: Vector3::new(cx, cy, -2.06),
                length: 4.11,
                wet_length: 4.11,
                area: 113.097,
                diameter: 12.0,
                cd: 0.61,
                heave_plate: false,
            };
            // The still-water segment runs on through the 12 m freeboard of the OC4 upper
            // columns, so a tilted platform gains buoyancy on its low side.
            let c = Segment {
                centre: Vector3::new(cx, cy, 0.5 * (CG_DEPTH + UPPER_FREEBOARD)),
                length: CG_DEPTH + UPPER_FREEBOARD,
                wet_length: CG_DEPTH,
                area: 113.097,
                diameter: 12.0,
                cd: 0.61,
                heave_plate: false,
            };
            add(&a, 0.63, plate_mass);
            add(&b, 0.63, 0.0);
            add(&c, 0.63, 0.0);
            segments.extend([a, b, c]);
        }
        for (z, l, wet) in [
            (-7.11, 6.0, 6.0),
            (-2.06, 4.11, 4.11),
            (
                0.5 * (CG_DEPTH + MAIN_FREEBOARD),
                CG_DEPTH + MAIN_FREEBOARD,
                CG_DEPTH,
            ),
        ] {
            let s = Segment {
                centre: Vector3::new(0.0, 0.0, z),
                length: l,
                wet_length: wet,
                area: 50.946,
                diameter: 8.054,
                cd: 0.56,
                heave_plate: false,
            };
            add(&s, 0.41034, 0.0);
            segments.push(s);
        }
        let mut m_rb = Matrix6::<f64>::zeros();
        m_rb[(0, 0)] = mass;
        m_rb[(1, 1)] = mass;
        m_rb[(2, 2)] = mass;
        m_rb[(3, 3)] = 1.1323e10;
        m_rb[(4, 4)] = 1.1308e10;
        m_rb[(5, 5)] = 1.2284e10;
        m_rb[(3, 5)] = -9.69e6;
        m_rb[(5, 3)] = -9.69e6;
        let inv_mass = (m_rb + m_add)
            .try_inverse()
            .expect("mass matrix is positive definite");
        let fairleads = vec![
            Vector3::new(-40.868, 0.0, -4.11),
            Vector3::new(20.434, -35.3927, -4.11),
            Vector3::new(20.434, 35.3927, -4.11),
        ];
        let anchors = vec![
            Vector3::new(-837.6, 0.0, -200.0),
            Vector3::new(418.8, -725.3829, -200.0),
            Vector3::new(418.8, 725.3829, -200.0),
        ];
        Self {
            data,
            segments,
            mass,
            inv_mass,
            fairleads,
            anchors,
            hub: Vector3::new(-7.748, 0.0, 99.889),
            j_r: 38_677_041.0,
            j_g: 534.116,
            k_d: 867_637_000.0,
            c_d: 6_215_000.0,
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
        let pos = Vector3::new(s[0], s[1], s[2] - CG_DEPTH);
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
            let fb = Vector3::new(0.0, 0.0, RHO_W * G * seg.area * sub);
            force += fb;
            moment += (at - pos).cross(&fb);
            let vs = vel + omega.cross(&arm_c);
            let v_ax = vs.dot(&e_z);
            let v_perp = vs - e_z * v_ax;
            let mut fd = -0.5 * RHO_W * seg.cd * seg.diameter * sub * v_perp.norm() * v_perp;
            if seg.heave_plate {
                fd += -0.5 * RHO_W * 4.8 * seg.area * v_ax.abs() * v_ax * e_z;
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
