//! Rotor aerodynamics: the NREL 5-MW Cp/Ct table and the actuator-disc models of FOWFSim-Dyn.
//!
//! * Table mode (the paper's 3-input mode): `Cp(lambda, beta)` and `Ct(lambda, beta)` by bilinear
//!   interpolation on the FOWFSim-Dyn / Homer grid (`paraVal.mat`: pitch -30..30 deg x tsr
//!   1..25.75), exactly as MATLAB `interp2` does in FOWFSim-Dyn. Outside the grid the arguments
//!   are clamped and the clamp is reported.
//! * Axial-induction mode: `Ct(a, gamma)` and `Cp(a, gamma)` of the yawed actuator disc
//!   (`Vortex`, the FOWFSim-Dyn default, with skew angle `chi = (1 + 0.6 a) gamma`:
//!   `K = cos g + tan(chi/2) sin g - a sec^2(chi/2)`, `Ct = 4 a K`, `Cp = 4 a (cos g - a) K`;
//!   also `Momentum` and `Glauert`).
//!
//! Pitch follows the OpenFAST convention (positive toward feather, negative toward stall).
//!
//! # References
//! Kheirabadi & Nagamune (2021), FOWFSim-Dyn, Ocean Eng. 234:109313 and its public code;
//! Jonkman et al. (2009), NREL/TP-500-38060.

use crate::ModelError;

/// The FOWFSim-Dyn / Homer Cp/Ct grid shipped with this crate (see `data/` for provenance).
pub const FOWFSIM_TABLE_CSV: &str = include_str!("../data/nrel5mw_cp_ct_fowfsim_paraval.csv");
/// The ROSCO NREL-5MW Cp/Ct/Cq table (pitch -5..30 deg), for cross-checks.
pub const ROSCO_TABLE_CSV: &str = include_str!("../data/nrel5mw_cp_ct_cq.csv");

/// A rectangular Cp/Ct table over (pitch, tip-speed ratio).
#[derive(Debug, Clone, PartialEq)]
pub struct CpCtTable {
    /// Pitch grid \[rad], ascending.
    pub pitch: Vec<f64>,
    /// Tip-speed-ratio grid [-], ascending.
    pub tsr: Vec<f64>,
    /// `cp[ip * tsr.len() + il]`.
    pub cp: Vec<f64>,
    /// `ct[ip * tsr.len() + il]`.
    pub ct: Vec<f64>,
}

/// Result of a table lookup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroCoefficients {
    /// Power coefficient.
    pub cp: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// True when lambda or beta had to be clamped into the table.
    pub clamped: bool,
}

/// The records of a comma-separated table: `#` comment lines and blank lines skipped, fields
/// trimmed, rows of any length; each with its 1-based line.
pub(crate) fn csv_records(
    text: &str,
) -> impl Iterator<Item = Result<(u64, csv::StringRecord), csv::Error>> + '_ {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes())
        .into_records()
        .map(|r| r.map(|rec| (rec.position().map_or(0, csv::Position::line), rec)))
        // An indented comment line is a record to the reader.
        .filter(|r| !matches!(r, Ok((_, rec)) if rec.get(0).is_some_and(|f| f.starts_with('#'))))
}

impl CpCtTable {
    /// Parses the long-format CSV (`pitch_deg,tsr,cp,ct[,cq]`, `#` comment lines).
    ///
    /// # Errors
    /// A malformed line, a non-rectangular grid or non-finite values.
    pub fn from_csv(text: &str) -> Result<Self, ModelError> {
        let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
        let mut header_seen = false;
        for record in csv_records(text) {
            let (line, f) = record.map_err(|e| ModelError::Data(format!("Cp/Ct table: {e}")))?;
            if !header_seen {
                header_seen = true;
                if f.get(0).is_some_and(|h| h.starts_with("pitch")) {
                    continue;
                }
            }
            if f.len() < 4 {
                return Err(ModelError::Data(format!(
                    "Cp/Ct table line {line}: expected pitch_deg,tsr,cp,ct"
                )));
            }
            let mut v = [0.0; 4];
            for (k, value) in v.iter_mut().enumerate() {
                *value = f[k].parse::<f64>().map_err(|e| {
                    ModelError::Data(format!(
                        "Cp/Ct table line {line}: field {} '{}': {e}",
                        k + 1,
                        &f[k]
                    ))
                })?;
                if !value.is_finite() {
                    return Err(ModelError::Data(format!(
                        "Cp/Ct table line {line}: non-finite value"
                    )));
                }
            }
            rows.push((v[0], v[1], v[2], v[3]));
        }
        let mut pitch: Vec<f64> = rows.iter().map(|r| r.0).collect();
        pitch.sort_by(f64::total_cmp);
        pitch.dedup();
        let mut tsr: Vec<f64> = rows.iter().map(|r| r.1).collect();
        tsr.sort_by(f64::total_cmp);
        tsr.dedup();
        if pitch.len() < 2 || tsr.len() < 2 || pitch.len() * tsr.len() != rows.len() {
            return Err(ModelError::Data(format!(
                "Cp/Ct table is not a full grid: {} pitch x {} tsr values but {} rows",
                pitch.len(),
                tsr.len(),
                rows.len()
            )));
        }
        let nl = tsr.len();
        let mut cp = vec![f64::NAN; rows.len()];
        let mut ct = vec![f64::NAN; rows.len()];
        for r in &rows {
            let ip = pitch
                .binary_search_by(|p| p.total_cmp(&r.0))
                .expect("pitch value present");
            let il = tsr
                .binary_search_by(|p| p.total_cmp(&r.1))
                .expect("tsr value present");
            cp[ip * nl + il] = r.2;
            ct[ip * nl + il] = r.3;
        }
        if cp.iter().any(|x| x.is_nan()) {
            return Err(ModelError::Data("Cp/Ct table has duplicate rows".into()));
        }
        Ok(Self {
            pitch: pitch.iter().map(|p| p.to_radians()).collect(),
            tsr,
            cp,
            ct,
        })
    }

    /// The FOWFSim-Dyn grid (the default of plant and controller), parsed once per process:
    /// every plant and controller instance starts from it, and a 100-turbine farm instantiates
    /// 101 of them.
    pub fn fowfsim() -> Self {
        static TABLE: std::sync::OnceLock<CpCtTable> = std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| {
                Self::from_csv(FOWFSIM_TABLE_CSV).expect("the shipped FOWFSim table parses")
            })
            .clone()
    }

    /// The ROSCO table (parsed once per process).
    pub fn rosco() -> Self {
        static TABLE: std::sync::OnceLock<CpCtTable> = std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| {
                Self::from_csv(ROSCO_TABLE_CSV).expect("the shipped ROSCO table parses")
            })
            .clone()
    }

    /// Bilinear lookup at tip-speed ratio `tsr` and pitch `pitch` \[rad]; arguments outside the
    /// grid are clamped (reported in [`AeroCoefficients::clamped`]).
    pub fn lookup(&self, tsr: f64, pitch: f64) -> AeroCoefficients {
        let (il, fl, cl) = locate(&self.tsr, tsr);
        let (ip, fp, cpc) = locate(&self.pitch, pitch);
        AeroCoefficients {
            cp: self.bilinear(&self.cp, (il, fl), (ip, fp)),
            ct: self.bilinear(&self.ct, (il, fl), (ip, fp)),
            clamped: cl || cpc,
        }
    }

    /// `Cp` alone, as [`Self::lookup`] gives it.
    pub fn cp(&self, tsr: f64, pitch: f64) -> f64 {
        self.cp_at(tsr, self.pitch_cell(pitch))
    }

    /// The pitch's cell of the grid, for repeated [`Self::cp_at`] at one pitch.
    pub fn pitch_cell(&self, pitch: f64) -> PitchCell {
        let (ip, fp, _) = locate(&self.pitch, pitch);
        PitchCell(ip, fp)
    }

    /// `Cp` at `tsr` and the pitch of `cell`, as [`Self::cp`] gives it.
    pub fn cp_at(&self, tsr: f64, cell: PitchCell) -> f64 {
        let (il, fl, _) = locate(&self.tsr, tsr);
        self.bilinear(&self.cp, (il, fl), (cell.0, cell.1))
    }

    #[inline]
    fn bilinear(&self, v: &[f64], (il, fl): (usize, f64), (ip, fp): (usize, f64)) -> f64 {
        let nl = self.tsr.len();
        let at = |i: usize, j: usize| v[i * nl + j];
        let a = at(ip, il) * (1.0 - fl) + at(ip, il + 1) * fl;
        let b = at(ip + 1, il) * (1.0 - fl) + at(ip + 1, il + 1) * fl;
        a * (1.0 - fp) + b * fp
    }
}

/// A pitch's cell in a [`CpCtTable`] and its fraction in the cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchCell(usize, f64);

impl CpCtTable {
    /// Largest `Cp` over the pitch interval `[pitch_lo, pitch_hi]` \[rad] at tip-speed ratio
    /// `tsr`. For a fixed `tsr` the bilinear `Cp` is piecewise linear in pitch with its kinks at
    /// the pitch nodes, so the maximum over the interval is at an end or at a node inside it:
    /// exact, from a handful of lookups.
    pub fn max_cp(&self, tsr: f64, pitch_lo: f64, pitch_hi: f64) -> f64 {
        let inside = self
            .pitch
            .iter()
            .copied()
            .filter(|&b| b > pitch_lo && b < pitch_hi);
        [pitch_lo, pitch_hi]
            .into_iter()
            .chain(inside)
            .map(|b| self.cp(tsr, b))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Cell index, fraction in the cell and clamp flag.
#[inline]
fn locate(grid: &[f64], x: f64) -> (usize, f64, bool) {
    let n = grid.len();
    let (lo, hi) = (grid[0], grid[n - 1]);
    let (xc, clamped) = if x.is_nan() || x < lo {
        (lo, true)
    } else if x > hi {
        (hi, true)
    } else {
        (x, false)
    };
    // The last node at or below xc (the cell a binary search finds), from the cell a uniform
    // grid would put it in: O(1) on the (uniform) shipped tables, correct on any ascending grid.
    // (A non-negative guess truncates to its floor; NaN or infinite ones start at 0.)
    let guess = (xc - lo) / (hi - lo) * (n - 1) as f64;
    let mut i = if guess.is_finite() {
        (guess.max(0.0) as usize).min(n - 1)
    } else {
        0
    };
    while i + 1 < n && grid[i + 1] <= xc {
        i += 1;
    }
    while i > 0 && grid[i] > xc {
        i -= 1;
    }
    let i = i.min(n - 2);
    let f = ((xc - grid[i]) / (grid[i + 1] - grid[i])).clamp(0.0, 1.0);
    (i, f, clamped)
}

/// Actuator-disc model of the axial-induction mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorDisc {
    /// Coleman-type vortex model with skew `chi = (1 + 0.6 a) gamma` (FOWFSim-Dyn default).
    #[default]
    Vortex,
    /// Plain momentum theory with `cos(gamma)` projection.
    Momentum,
    /// Glauert's yawed momentum theory.
    Glauert,
}

impl ActuatorDisc {
    /// `(Ct, Cp)` for axial induction `a` and relative yaw `gamma` \[rad].
    pub fn coefficients(self, a: f64, gamma: f64) -> (f64, f64) {
        let c = gamma.cos();
        match self {
            ActuatorDisc::Vortex => {
                let chi = (1.0 + 0.6 * a) * gamma;
                let half = 0.5 * chi;
                let k = c + half.tan() * gamma.sin() - a / (half.cos() * half.cos());
                (4.0 * a * k, 4.0 * a * (c - a) * k)
            }
            ActuatorDisc::Momentum => (4.0 * a * (c - a), 4.0 * a * (c - a) * (c - a)),
            ActuatorDisc::Glauert => {
                let s = (1.0 - a * (2.0 * c - a)).max(0.0).sqrt();
                (4.0 * a * s, 4.0 * a * (c - a) * s)
            }
        }
    }
}

#[cfg(test)]
mod tests {

    /// The binary search `locate` replaced, as the reference.
    fn locate_by_search(grid: &[f64], x: f64) -> (usize, f64, bool) {
        let n = grid.len();
        let (lo, hi) = (grid[0], grid[n - 1]);
        let (xc, clamped) = if x.is_nan() || x < lo {
            (lo, true)
        } else if x > hi {
            (hi, true)
        } else {
            (x, false)
        };
        let i = match grid.binary_search_by(|g| g.total_cmp(&xc)) {
            Ok(i) => i.min(n - 2),
            Err(i) => (i.max(1) - 1).min(n - 2),
        };
        let f = ((xc - grid[i]) / (grid[i + 1] - grid[i])).clamp(0.0, 1.0);
        (i, f, clamped)
    }

    proptest::proptest! {
        #[test]
        fn locate_finds_the_cell_a_binary_search_finds(
            steps in proptest::collection::vec(0.01f64..3.0, 1..40),
            start in -5.0f64..5.0,
            at in -0.2f64..1.2,
            node in 0usize..40,
        ) {
            let mut grid = vec![start];
            for s in &steps {
                grid.push(grid.last().unwrap() + s);
            }
            let (lo, hi) = (grid[0], *grid.last().unwrap());
            for x in [lo + at * (hi - lo), grid[node.min(grid.len() - 1)], f64::NAN] {
                proptest::prop_assert_eq!(locate(&grid, x), locate_by_search(&grid, x), "x = {}", x);
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn max_cp_is_the_maximum_of_a_fine_pitch_scan(
            tsr in 2.0f64..14.0,
            lo_deg in -35.0f64..-1.0,
            width_deg in 0.5f64..30.0,
        ) {
            let t = CpCtTable::fowfsim();
            let (lo, hi) = (lo_deg.to_radians(), (lo_deg + width_deg).min(2.0).to_radians());
            let best = t.max_cp(tsr, lo, hi);
            // A 0.001 deg scan never beats it and comes within the scan's resolution of it.
            let n = ((hi - lo).to_degrees() * 1000.0).ceil() as usize;
            let scan = (0..=n)
                .map(|k| t.lookup(tsr, lo + (hi - lo) * k as f64 / n as f64).cp)
                .fold(f64::NEG_INFINITY, f64::max);
            proptest::prop_assert!(scan <= best + 1e-12, "scan {} above {}", scan, best);
            proptest::prop_assert!(best - scan < 1e-4, "scan {} far below {}", scan, best);
        }
    }

    use super::*;

    #[test]
    fn a3_table_nodes_are_exact() {
        let t = CpCtTable::fowfsim();
        assert_eq!(t.pitch.len(), 100);
        assert_eq!(t.tsr.len(), 100);
        let n = t.lookup(7.5, (-0.303030303030_f64).to_radians());
        assert!(
            (n.cp - 0.498624).abs() < 2e-6 && (n.ct - 0.810540).abs() < 2e-6,
            "{n:?}"
        );
        let p = t.lookup(7.5, 0.303030303030_f64.to_radians());
        assert!(
            (p.cp - 0.497032).abs() < 2e-6 && (p.ct - 0.779178).abs() < 2e-6,
            "{p:?}"
        );
    }

    #[test]
    fn a4_bilinear_matches_interp2() {
        let t = CpCtTable::fowfsim();
        for (beta, tsr, cp, ct) in [
            (0.0, 7.5, 0.497828, 0.794859),
            (-7.358, 5.702, 0.252737, 0.696128),
            (-20.0, 5.702, -0.397374, 0.579434),
        ] {
            let c = t.lookup(tsr, f64::to_radians(beta));
            assert!(
                (c.cp - cp).abs() < 1e-6,
                "cp at ({beta}, {tsr}): {} vs {cp}",
                c.cp
            );
            assert!(
                (c.ct - ct).abs() < 1e-6,
                "ct at ({beta}, {tsr}): {} vs {ct}",
                c.ct
            );
            assert!(!c.clamped);
        }
    }

    #[test]
    fn a1_a2_rosco_table_nodes() {
        let t = CpCtTable::rosco();
        for (beta, tsr, cp, ct) in [
            (0.0, 7.5, 0.465861, 0.778188),
            (-5.0, 5.5, 0.306243, 0.634417),
            (20.0, 3.5, 0.069499, 0.083356),
        ] {
            let c = t.lookup(tsr, f64::to_radians(beta));
            assert!((c.cp - cp).abs() < 1e-9 && (c.ct - ct).abs() < 1e-9);
        }
    }

    #[test]
    fn lookup_clamps_outside_the_grid() {
        let t = CpCtTable::fowfsim();
        let c = t.lookup(40.0, 1.0);
        assert!(c.clamped && c.cp.is_finite());
        let c = t.lookup(f64::NAN, 0.0);
        assert!(c.clamped && c.cp.is_finite());
    }

    #[test]
    fn w1_vortex_ct() {
        let (ct0, _) = ActuatorDisc::Vortex.coefficients(0.3, 0.0);
        let (ct20, _) = ActuatorDisc::Vortex.coefficients(0.3, 20f64.to_radians());
        assert!((ct0 - 0.8400).abs() < 1e-4);
        assert!((ct20 - 0.8377).abs() < 1e-4, "{ct20}");
        let (_, cp0) = ActuatorDisc::Vortex.coefficients(0.3, 0.0);
        assert!((cp0 - 4.0 * 0.3 * 0.49).abs() < 1e-12);
    }

    #[test]
    fn malformed_table_is_rejected_with_a_line_number() {
        let e = CpCtTable::from_csv("pitch_deg,tsr,cp,ct\n0,1,0.1\n").unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        let e = CpCtTable::from_csv("0,1,0.1,0.2\n0,2,x,0.2\n").unwrap_err();
        assert!(e.to_string().contains("'x'"), "{e}");
    }
}
