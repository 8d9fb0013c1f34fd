//! The Table 1 limits a controller instance runs with: each one the scenario's parameter value
//! for that instance, or else the start value in its FMU's modelDescription (the FMU's own
//! default). Nothing is retyped here: the names are the controller FMU's parameters.

use crate::master::Plan;

const DEG: f64 = std::f64::consts::PI / 180.0;
use plant_model::reference::RPM;

/// The controller FMU's parameters of the limits, in the order of [`Limits`]' fields.
pub const LIMIT_PARAMETERS: [&str; 9] = [
    "pitch_min",
    "pitch_max",
    "pitch_rate_max",
    "yaw_max",
    "yaw_rate_max",
    "torque_max",
    "torque_rate_max",
    "generator_speed_min",
    "generator_speed_max",
];

/// The limits of one controller instance, in SI units as the FMU has them; NaN for a limit
/// the instance has no value for (a controller without that parameter).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lowest pitch \[rad].
    pub pitch_min: f64,
    /// Highest pitch \[rad].
    pub pitch_max: f64,
    /// Largest pitch rate [rad/s].
    pub pitch_rate: f64,
    /// Largest |yaw| \[rad].
    pub yaw_max: f64,
    /// Largest yaw rate [rad/s].
    pub yaw_rate: f64,
    /// Largest generator torque [N m] (the lowest is 0).
    pub torque_max: f64,
    /// Largest generator torque rate [N m/s].
    pub torque_rate: f64,
    /// Lowest generator speed [rad/s].
    pub speed_min: f64,
    /// Highest generator speed [rad/s].
    pub speed_max: f64,
}

impl Limits {
    /// No limits (every one NaN).
    pub const NONE: Limits = Limits {
        pitch_min: f64::NAN,
        pitch_max: f64::NAN,
        pitch_rate: f64::NAN,
        yaw_max: f64::NAN,
        yaw_rate: f64::NAN,
        torque_max: f64::NAN,
        torque_rate: f64::NAN,
        speed_min: f64::NAN,
        speed_max: f64::NAN,
    };

    /// The limits of instance `instance` of the plan.
    pub fn of_instance(plan: &Plan, instance: usize) -> Self {
        let v = |name: &str| parameter(plan, instance, name).unwrap_or(f64::NAN);
        Self {
            pitch_min: v("pitch_min"),
            pitch_max: v("pitch_max"),
            pitch_rate: v("pitch_rate_max"),
            yaw_max: v("yaw_max"),
            yaw_rate: v("yaw_rate_max"),
            torque_max: v("torque_max"),
            torque_rate: v("torque_rate_max"),
            speed_min: v("generator_speed_min"),
            speed_max: v("generator_speed_max"),
        }
    }

    /// In display units: deg, deg/s, kN m, kN m/s, rpm.
    pub fn display(&self) -> Limits {
        Limits {
            pitch_min: self.pitch_min / DEG,
            pitch_max: self.pitch_max / DEG,
            pitch_rate: self.pitch_rate / DEG,
            yaw_max: self.yaw_max / DEG,
            yaw_rate: self.yaw_rate / DEG,
            torque_max: self.torque_max / 1000.0,
            torque_rate: self.torque_rate / 1000.0,
            speed_min: self.speed_min / RPM,
            speed_max: self.speed_max / RPM,
        }
    }
}

/// A parameter of instance `instance` as it runs: the scenario's value, else the start value
/// of its model description; `None` when it has neither.
pub fn parameter(plan: &Plan, instance: usize, name: &str) -> Option<f64> {
    let ip = &plan.instances[instance];
    let full = format!("{}.{name}", ip.name);
    ip.parameters
        .iter()
        .find(|(v, _)| v.name == full)
        .map(|(_, value)| value.as_f64())
        .or_else(|| {
            plan.model_description(instance)
                .variable(name)
                .and_then(|v| v.start_real())
        })
}

/// A limit as the summary names it: at most 4 decimals, no trailing zeros (`-30`, `47.4029`,
/// `669.3`).
pub fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn limits_are_named_shortly() {
        assert_eq!(short(-29.999999999999996), "-30");
        assert_eq!(short(47.402910000000006), "47.4029");
        assert_eq!(short(669.2999999999998), "669.3");
        assert_eq!(short(0.3), "0.3");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(1173.7), "1173.7");
    }
}

#[cfg(test)]
mod plan_tests {
    use super::*;
    use crate::master::{Model, Slave};
    use crate::scenario::ScenarioFile;
    use fmi2_host::{HostError, LogSink, ModelDescription};
    use std::path::Path;

    const XML: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="ctl" guid="g">
  <CoSimulation modelIdentifier="ctl"/>
  <ModelVariables>
    <ScalarVariable name="yaw_rate_max" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="0.005"/></ScalarVariable>
    <ScalarVariable name="torque_max" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Real start="47402.91"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    struct Described(ModelDescription);

    impl Model for Described {
        fn model_description(&self) -> &ModelDescription {
            &self.0
        }
        fn instantiate(&self, _: &str, _: LogSink) -> Result<Box<dyn Slave>, HostError> {
            unreachable!("resolved only")
        }
    }

    #[test]
    fn a_limit_is_the_scenario_value_else_the_model_default() {
        let text = "[run]\nstop_time = 1.0\nstep = 1.0\n[[fmu]]\nname = \"c\"\npath = \"c.fmu\"\n\
                    [[instance]]\nname = \"a\"\nfmu = \"c\"\nparameters = { yaw_rate_max = 0.01 }\n\
                    [[instance]]\nname = \"b\"\nfmu = \"c\"\n";
        let file = ScenarioFile::parse(Path::new("s.toml"), text.into()).unwrap();
        let md = ModelDescription::from_xml(XML).unwrap();
        let plan = Plan::resolve_with(file, |_, _| {
            Ok(Box::new(Described(md.clone())) as Box<dyn Model>)
        })
        .unwrap();
        let (a, b) = (Limits::of_instance(&plan, 0), Limits::of_instance(&plan, 1));
        assert_eq!((a.yaw_rate, b.yaw_rate), (0.01, 0.005));
        assert_eq!((a.torque_max, b.torque_max), (47_402.91, 47_402.91));
        // A limit the controller does not have.
        assert!(a.pitch_min.is_nan() && a.display().pitch_min.is_nan());
        assert_eq!(parameter(&plan, 1, "no_such"), None);
    }
}
