//! A turbine type: every fact of a floating wind turbine that the plant, the turbine controller,
//! the farm controller, the studies and the figures need, in one value ([`TurbineType`]), in SI
//! units (radians, rad/s, N m, W). The built-in type is the paper's: the NREL 5-MW reference
//! turbine (Jonkman et al. 2009, NREL/TP-500-38060) on the OC4 DeepCwind semi-submersible
//! (Robertson et al. 2014, NREL/TP-5000-60601) as FOWFSim-Dyn models it
//! ([`TurbineType::nrel_5mw_oc4`]); the paper's Table 1 gives the input limits.
//!
//! The type is serde-serialisable, so that a turbine can come from a file; [`TurbineType::validate`]
//! checks that its values are physical. The parameter structs of the models
//! ([`crate::farm::RotorParams`], [`crate::farm::PlatformParams`], [`crate::mooring::MooringParams`],
//! the controller's parameters) take their defaults from the built-in type. What belongs to the
//! paper's case rather than to the turbine (the 920 m lines of its farm, its 14 m/s wind, the
//! 13 MW demand) is in [`crate::reference`].

use crate::reference::RPM;
use crate::{Bounds, ModelError};
use serde::{Deserialize, Serialize};

/// Standard gravity as the models use it \[m/s^2].
pub const GRAVITY: f64 = 9.81;

/// Every fact of a turbine type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineType {
    /// Name (a built-in type's name, or the file's).
    pub name: String,
    /// Rotor.
    pub rotor: Rotor,
    /// Drivetrain and generator.
    pub drivetrain: Drivetrain,
    /// Operating range and the set-points of the turbine controller.
    pub operation: Operation,
    /// Saturations and rate limits of the control inputs (the paper's Table 1).
    pub limits: InputLimits,
    /// Floating platform.
    pub platform: Platform,
    /// Mooring system.
    pub mooring: MooringData,
    /// The Cp/Ct table: `fowfsim` (the FOWFSim-Dyn grid) or `rosco` (the ROSCO NREL 5-MW
    /// table), built into the binaries.
    pub cp_ct_table: String,
}

/// Rotor geometry and aerodynamics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Rotor diameter D \[m].
    pub diameter: f64,
    /// Hub height above the still-water line \[m].
    pub hub_height: f64,
    /// Peak power coefficient of the Cp table [-] (the farm controller's power model).
    pub cp_max: f64,
}

/// Drivetrain and generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drivetrain {
    /// Gearbox ratio N [-] (1 for a direct drive).
    pub gear_ratio: f64,
    /// Drivetrain inertia about the low-speed shaft [kg m^2].
    pub inertia: f64,
    /// Generator efficiency [-].
    pub generator_efficiency: f64,
    /// Rotor inertia about the shaft [kg m^2] (the 15-state model's two-mass drivetrain).
    pub rotor_inertia: f64,
    /// Generator inertia about the high-speed shaft [kg m^2].
    pub generator_inertia: f64,
    /// Shaft torsional stiffness [N m/rad].
    pub shaft_stiffness: f64,
    /// Shaft torsional damping [N m s/rad].
    pub shaft_damping: f64,
}

/// Operating range and controller set-points. Shaft speeds are held in rpm as turbine data
/// sheets (and ROSCO and windIO files) give them; the methods convert them to rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operation {
    /// Rated electrical power \[W].
    pub rated_power: f64,
    /// Lower limit of the generator speed \[rpm].
    pub generator_speed_min_rpm: f64,
    /// Rated (and upper limit of the) generator speed \[rpm].
    pub generator_speed_max_rpm: f64,
    /// The power regulator's generator-speed reference \[rpm].
    pub generator_speed_ref_rpm: f64,
    /// Share of the available power the regulator asks for [-] (its margin for the wind's
    /// error; the farm controller's power model uses the same share).
    pub available_power_share: f64,
    /// Rotor speed at the start of a rotor-mode run \[rpm].
    pub initial_rotor_speed_rpm: f64,
    /// Cut-in wind speed \[m/s] (below it the plant's axial-induction mode sets a = 0).
    pub cut_in_speed: f64,
    /// Cut-out wind speed \[m/s] (10-min mean).
    pub cut_out_speed: f64,
}

/// Saturations and rate limits of the control inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputLimits {
    /// Lowest blade pitch \[rad].
    pub pitch_min: f64,
    /// Highest blade pitch \[rad].
    pub pitch_max: f64,
    /// Pitch rate limit \[rad/s].
    pub pitch_rate_max: f64,
    /// Nacelle yaw limit (either side) \[rad].
    pub yaw_max: f64,
    /// Yaw rate limit \[rad/s].
    pub yaw_rate_max: f64,
    /// Highest generator torque \[N m].
    pub torque_max: f64,
    /// Generator torque rate limit \[N m/s].
    pub torque_rate_max: f64,
}

/// Floating platform: the plant's horizontal model and the 15-state model's rigid body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Platform {
    /// Structural mass of the plant's surge/sway model \[kg].
    pub mass: f64,
    /// Horizontal added mass \[kg].
    pub added_mass: f64,
    /// Quadratic drag factor C_q = 0.5 rho_w sum Cd A [N s^2/m^2].
    pub drag_factor: f64,
    /// Linear damping [N s/m] (FOWFSim-Dyn's undocumented 1e6 damper).
    pub linear_damping: f64,
    /// The semi-submersible's hull as the 15-state prediction model sees it.
    pub hull: SemiSubmersible,
}

/// A three-column semi-submersible with a main column (the OC4 DeepCwind geometry): members as
/// cylinder segments (heave plate, base, still-water column), rigid-body inertia and the rotor
/// hub's position. Positions are from the centre of gravity's vertical, z up from the
/// still-water line unless named otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SemiSubmersible {
    /// Water density [kg/m^3].
    pub water_density: f64,
    /// Total mass (platform, tower and rotor-nacelle assembly) \[kg].
    pub mass: f64,
    /// Roll, pitch, yaw inertias about the centre of gravity [kg m^2].
    pub inertia: [f64; 3],
    /// Roll-yaw product of inertia [kg m^2].
    pub inertia_xz: f64,
    /// Depth of the centre of gravity below the still-water line \[m].
    pub cg_depth: f64,
    /// Horizontal (x, y) positions of the offset columns \[m].
    pub offset_columns: Vec<[f64; 2]>,
    /// Freeboard of the offset (upper) columns \[m].
    pub upper_freeboard: f64,
    /// Freeboard of the main column \[m].
    pub main_freeboard: f64,
    /// Heave plate (base) segment of the offset columns: centre z, length, area, diameter, Cd.
    pub heave_plate: Member,
    /// Base column segment of the offset columns above the heave plate.
    pub base_column: Member,
    /// Upper column's section (its still-water segment runs from the base column through the
    /// freeboard, so its centre and length follow from the centre of gravity's depth).
    pub upper_column: Section,
    /// Main column's section (its segments have the offset columns' heights).
    pub main_column: Section,
    /// Transverse added-mass coefficient of the offset columns [-].
    pub added_mass_coefficient: f64,
    /// Transverse added-mass coefficient of the main column [-].
    pub main_added_mass_coefficient: f64,
    /// Axial added-mass coefficient of a heave plate (times rho (2/3) pi r^3) [-].
    pub heave_plate_added_mass_coefficient: f64,
    /// Axial drag coefficient of a heave plate [-].
    pub heave_plate_axial_drag: f64,
    /// Fairlead positions relative to the centre of gravity's vertical \[m] (x, y, z).
    pub fairleads: Vec<[f64; 3]>,
    /// Anchor positions relative to the neutral platform centre \[m] (x, y, z).
    pub anchors: Vec<[f64; 3]>,
    /// Rotor hub position relative to the centre of gravity \[m].
    pub hub: [f64; 3],
}

/// The cross-section of a cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Cross-section area [m^2].
    pub area: f64,
    /// Diameter \[m].
    pub diameter: f64,
    /// Transverse drag coefficient [-].
    pub drag_coefficient: f64,
}

/// A cylinder segment of a hull.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Member {
    /// Centre height \[m] (z up from the centre of gravity).
    pub centre_z: f64,
    /// Length \[m].
    pub length: f64,
    /// Cross-section area [m^2].
    pub area: f64,
    /// Diameter \[m].
    pub diameter: f64,
    /// Transverse drag coefficient [-].
    pub drag_coefficient: f64,
}

/// Mooring system: identical catenary lines spread around the platform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MooringData {
    /// The type's unstretched line length \[m] (a farm may use longer lines, as the paper's).
    pub line_length: f64,
    /// Line mass per unit length in water, as weight: wet weight per length [N/m].
    pub weight_per_length: f64,
    /// Axial stiffness EA \[N].
    pub axial_stiffness: f64,
    /// Seabed friction coefficient [-].
    pub seabed_friction: f64,
    /// Water depth \[m].
    pub water_depth: f64,
    /// Fairlead depth below the still-water line \[m].
    pub fairlead_depth: f64,
    /// Fairlead radius from the platform centre \[m].
    pub fairlead_radius: f64,
    /// Anchor radius from the neutral platform centre \[m].
    pub anchor_radius: f64,
    /// Line headings \[rad] (x downwind), one per line.
    pub headings: Vec<f64>,
}

impl Operation {
    /// Lower limit of the generator speed \[rad/s].
    pub fn generator_speed_min(&self) -> f64 {
        self.generator_speed_min_rpm * RPM
    }

    /// Rated (and upper limit of the) generator speed \[rad/s].
    pub fn generator_speed_max(&self) -> f64 {
        self.generator_speed_max_rpm * RPM
    }

    /// The power regulator's generator-speed reference \[rad/s].
    pub fn generator_speed_ref(&self) -> f64 {
        self.generator_speed_ref_rpm * RPM
    }

    /// Rotor speed at the start of a rotor-mode run \[rad/s].
    pub fn initial_rotor_speed(&self) -> f64 {
        self.initial_rotor_speed_rpm * RPM
    }
}

impl Default for TurbineType {
    fn default() -> Self {
        Self::nrel_5mw_oc4().clone()
    }
}

impl TurbineType {
    /// Name of the built-in type.
    pub const NREL_5MW_OC4: &'static str = "nrel-5mw-oc4";

    /// The paper's turbine: the NREL 5-MW on the OC4 semi-submersible, with the paper's Table 1
    /// limits (built once per process).
    pub fn nrel_5mw_oc4() -> &'static TurbineType {
        static TYPE: std::sync::OnceLock<TurbineType> = std::sync::OnceLock::new();
        TYPE.get_or_init(nrel_5mw_oc4)
    }

    /// A built-in type by name.
    ///
    /// # Errors
    /// An unknown name, with the names there are.
    pub fn builtin(name: &str) -> Result<&'static TurbineType, ModelError> {
        match name {
            Self::NREL_5MW_OC4 => Ok(Self::nrel_5mw_oc4()),
            other => Err(ModelError::Parameter(format!(
                "unknown turbine type '{other}' (built-in: {})",
                Self::NREL_5MW_OC4
            ))),
        }
    }

    /// Rated generator torque on the high-speed shaft \[N m]: rated power over efficiency times
    /// rated generator speed.
    pub fn rated_generator_torque(&self) -> f64 {
        // The published form (rpm x 2 pi / 60 in the denominator), which the plant's initial
        // torque has always had, bit for bit.
        self.operation.rated_power
            / (self.drivetrain.generator_efficiency
                * self.operation.generator_speed_max_rpm
                * std::f64::consts::TAU
                / 60.0)
    }

    /// Vertical fairlead-to-anchor span of the mooring lines \[m].
    pub fn mooring_vertical_span(&self) -> f64 {
        self.mooring.water_depth - self.mooring.fairlead_depth
    }

    /// Checks that every value is physical (positive sizes, ordered ranges, finite numbers).
    ///
    /// # Errors
    /// The first value outside its range, named with the type and its limit.
    pub fn validate(&self) -> Result<(), ModelError> {
        let named = |b: Bounds, v: f64| {
            b.check(v)
                .map_err(|e| ModelError::Parameter(format!("turbine type '{}': {e}", self.name)))
        };
        let r = &self.rotor;
        named(Bounds::new("rotor.diameter", 1.0, 500.0, "m"), r.diameter)?;
        named(
            Bounds::new("rotor.hub_height", 1.0, 500.0, "m"),
            r.hub_height,
        )?;
        named(
            Bounds::new("rotor.cp_max", 0.01, 16.0 / 27.0, "-"),
            r.cp_max,
        )?;
        let d = &self.drivetrain;
        named(
            Bounds::new("drivetrain.gear_ratio", 1.0, 1000.0, "-"),
            d.gear_ratio,
        )?;
        named(
            Bounds::new("drivetrain.inertia", 1.0, 1e12, "kg.m2"),
            d.inertia,
        )?;
        named(
            Bounds::new("drivetrain.generator_efficiency", 0.1, 1.0, "-"),
            d.generator_efficiency,
        )?;
        let o = &self.operation;
        named(
            Bounds::new("operation.rated_power", 1e5, 1e8, "W"),
            o.rated_power,
        )?;
        named(
            Bounds::new("operation.generator_speed_max_rpm", 0.01, 1e4, "rpm"),
            o.generator_speed_max_rpm,
        )?;
        named(
            Bounds::new(
                "operation.generator_speed_min_rpm",
                0.0,
                o.generator_speed_max_rpm,
                "rpm",
            ),
            o.generator_speed_min_rpm,
        )?;
        named(
            Bounds::new(
                "operation.generator_speed_ref_rpm",
                o.generator_speed_min_rpm,
                o.generator_speed_max_rpm,
                "rpm",
            ),
            o.generator_speed_ref_rpm,
        )?;
        named(
            Bounds::new("operation.initial_rotor_speed_rpm", 0.0, 100.0, "rpm"),
            o.initial_rotor_speed_rpm,
        )?;
        named(
            Bounds::new("operation.available_power_share", 0.5, 1.0, "-"),
            o.available_power_share,
        )?;
        named(
            Bounds::new("operation.cut_in_speed", 0.0, 20.0, "m/s"),
            o.cut_in_speed,
        )?;
        named(
            Bounds::new("operation.cut_out_speed", o.cut_in_speed, 80.0, "m/s"),
            o.cut_out_speed,
        )?;
        let l = &self.limits;
        named(
            Bounds::new("limits.pitch_max", l.pitch_min, 90f64.to_radians(), "rad"),
            l.pitch_max,
        )?;
        named(
            Bounds::new("limits.pitch_rate_max", 1e-6, 1.0, "rad/s"),
            l.pitch_rate_max,
        )?;
        named(
            Bounds::new("limits.yaw_max", 0.0, std::f64::consts::FRAC_PI_2, "rad"),
            l.yaw_max,
        )?;
        named(
            Bounds::new("limits.yaw_rate_max", 1e-6, 1.0, "rad/s"),
            l.yaw_rate_max,
        )?;
        named(
            Bounds::new("limits.torque_max", 1.0, 1e9, "N.m"),
            l.torque_max,
        )?;
        named(
            Bounds::new("limits.torque_rate_max", 1.0, 1e9, "N.m/s"),
            l.torque_rate_max,
        )?;
        let p = &self.platform;
        named(Bounds::new("platform.mass", 1.0, 1e10, "kg"), p.mass)?;
        named(
            Bounds::new("platform.added_mass", 0.0, 1e10, "kg"),
            p.added_mass,
        )?;
        named(
            Bounds::new("platform.drag_factor", 0.0, 1e10, "N.s2/m2"),
            p.drag_factor,
        )?;
        let m = &self.mooring;
        named(
            Bounds::new("mooring.water_depth", 1.0, 1e4, "m"),
            m.water_depth,
        )?;
        named(
            Bounds::new("mooring.fairlead_depth", 0.0, m.water_depth, "m"),
            m.fairlead_depth,
        )?;
        named(
            Bounds::new("mooring.anchor_radius", m.fairlead_radius, 1e5, "m"),
            m.anchor_radius,
        )?;
        named(
            Bounds::new("mooring.weight_per_length", 1e-3, 1e6, "N/m"),
            m.weight_per_length,
        )?;
        named(
            Bounds::new("mooring.axial_stiffness", 1.0, 1e13, "N"),
            m.axial_stiffness,
        )?;
        if m.headings.is_empty() || m.headings.iter().any(|h| !h.is_finite()) {
            return Err(ModelError::Parameter(format!(
                "turbine type '{}': mooring.headings must hold at least one finite heading",
                self.name
            )));
        }
        if !matches!(self.cp_ct_table.as_str(), "fowfsim" | "rosco") {
            return Err(ModelError::Parameter(format!(
                "turbine type '{}': cp_ct_table = '{}' is not a built-in table (fowfsim, rosco)",
                self.name, self.cp_ct_table
            )));
        }
        Ok(())
    }
}

/// The NREL 5-MW on the OC4 semi-submersible. The values are written as their sources give them
/// (rpm, degrees) and converted once here.
fn nrel_5mw_oc4() -> TurbineType {
    let cg_depth = 9.889;
    TurbineType {
        name: TurbineType::NREL_5MW_OC4.to_string(),
        rotor: Rotor {
            diameter: 126.0,
            hub_height: 90.0,
            cp_max: 0.482,
        },
        drivetrain: Drivetrain {
            gear_ratio: 97.0,
            inertia: 4.3703e7,
            generator_efficiency: 0.944,
            // J_r + N^2 J_g equals the plant's 43.70e6.
            rotor_inertia: 38_677_041.0,
            generator_inertia: 534.116,
            shaft_stiffness: 867_637_000.0,
            shaft_damping: 6_215_000.0,
        },
        operation: Operation {
            rated_power: 5.0e6,
            // The rotor's 6.9 rpm cut-in speed times the gearbox ratio.
            generator_speed_min_rpm: 669.3,
            generator_speed_max_rpm: 1173.7,
            // 3.7 % below the upper limit.
            generator_speed_ref_rpm: 1130.0,
            available_power_share: 0.97,
            initial_rotor_speed_rpm: 12.1,
            cut_in_speed: 3.0,
            cut_out_speed: 25.0,
        },
        limits: InputLimits {
            pitch_min: (-30f64).to_radians(),
            pitch_max: 0.0,
            pitch_rate_max: 8f64.to_radians(),
            yaw_max: 60f64.to_radians(),
            yaw_rate_max: 0.3f64.to_radians(),
            torque_max: 47_402.91,
            torque_rate_max: 15_000.0,
        },
        platform: Platform {
            mass: 1.4e7,
            added_mass: 8_779_898.6,
            drag_factor: 346_436.0,
            linear_damping: 1.0e6,
            hull: SemiSubmersible {
                water_density: 1025.0,
                mass: 14_072_718.0,
                inertia: [1.1323e10, 1.1308e10, 1.2284e10],
                inertia_xz: -9.69e6,
                cg_depth,
                offset_columns: vec![[-28.87, 0.0], [14.43, -25.0], [14.43, 25.0]],
                upper_freeboard: 12.0,
                main_freeboard: 10.0,
                heave_plate: Member {
                    centre_z: -7.11,
                    length: 6.0,
                    area: 452.39,
                    diameter: 24.0,
                    drag_coefficient: 0.68,
                },
                base_column: Member {
                    centre_z: -2.06,
                    length: 4.11,
                    area: 113.097,
                    diameter: 12.0,
                    drag_coefficient: 0.61,
                },
                upper_column: Section {
                    area: 113.097,
                    diameter: 12.0,
                    drag_coefficient: 0.61,
                },
                main_column: Section {
                    area: 50.946,
                    diameter: 8.054,
                    drag_coefficient: 0.56,
                },
                added_mass_coefficient: 0.63,
                main_added_mass_coefficient: 0.41034,
                heave_plate_added_mass_coefficient: 0.67,
                heave_plate_axial_drag: 4.8,
                fairleads: vec![
                    [-40.868, 0.0, -4.11],
                    [20.434, -35.3927, -4.11],
                    [20.434, 35.3927, -4.11],
                ],
                anchors: vec![
                    [-837.6, 0.0, -200.0],
                    [418.8, -725.3829, -200.0],
                    [418.8, 725.3829, -200.0],
                ],
                hub: [-7.748, 0.0, 99.889],
            },
        },
        mooring: MooringData {
            line_length: 835.5,
            weight_per_length: GRAVITY * 108.63,
            axial_stiffness: 753.6e6,
            seabed_friction: 1.0,
            water_depth: 200.0,
            fairlead_depth: 14.0,
            fairlead_radius: 40.87,
            anchor_radius: 837.6,
            headings: vec![60f64.to_radians(), 180f64.to_radians(), 300f64.to_radians()],
        },
        cp_ct_table: "fowfsim".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_type_is_valid_and_round_trips_through_toml() {
        let t = TurbineType::nrel_5mw_oc4();
        t.validate().unwrap();
        let text = toml::to_string(t).unwrap();
        let back: TurbineType = toml::from_str(&text).unwrap();
        assert_eq!(&back, t);
        assert_eq!(
            TurbineType::builtin("nrel-5mw-oc4").unwrap().name,
            "nrel-5mw-oc4"
        );
        let e = TurbineType::builtin("iea-22mw").unwrap_err().to_string();
        assert!(e.contains("iea-22mw") && e.contains("nrel-5mw-oc4"), "{e}");
    }

    #[test]
    fn rated_torque_is_the_published_value() {
        // Jonkman et al. (2009) Table 7-1: 43,093.55 N m at 1173.7 rpm and 94.4 % efficiency.
        let t = TurbineType::nrel_5mw_oc4();
        let torque = t.rated_generator_torque();
        assert!((torque - 43_093.55).abs() < 1.0, "{torque}");
        let electrical =
            torque * t.operation.generator_speed_max() * t.drivetrain.generator_efficiency;
        assert!((electrical - t.operation.rated_power).abs() < 1e-6);
        assert_eq!(t.mooring_vertical_span(), 186.0);
    }

    #[test]
    fn an_unphysical_type_is_refused_with_the_value_named() {
        let mut t = TurbineType::nrel_5mw_oc4().clone();
        t.operation.generator_speed_ref_rpm = 2.0 * t.operation.generator_speed_max_rpm;
        let e = t.validate().unwrap_err().to_string();
        assert!(e.contains("generator_speed_ref"), "{e}");
        let mut t = TurbineType::nrel_5mw_oc4().clone();
        t.cp_ct_table = "mine".into();
        assert!(t.validate().unwrap_err().to_string().contains("mine"));
    }
}
