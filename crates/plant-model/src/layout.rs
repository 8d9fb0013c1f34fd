//! Farm layouts: a rows x columns grid or an explicit list of turbine sites, read from TOML.
//!
//! Each site has a neutral position (the centre of its anchor pattern) and an initial position
//! (where the platform starts; the paper starts 84 m downwind of neutral). `x` is downwind.
//!
//! ```toml
//! # grid form
//! [grid]
//! rows = 1          # across the wind (y)
//! columns = 3       # along the wind (x)
//! spacing_x = 882.0 # m
//! spacing_y = 882.0 # m
//! initial_offset_x = 84.0  # m, initial surge offset of every platform
//! initial_offset_y = 0.0
//!
//! # or explicit form
//! [[turbine]]
//! neutral = [0.0, 0.0]
//! initial = [84.0, 0.0]   # optional, defaults to neutral
//! ```

use crate::ModelError;

/// The layout file's name in an FMU's `resources/`.
pub const FARM_FILE: &str = "farm.toml";
use serde::{Deserialize, Serialize};

/// One turbine site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Neutral (anchor-pattern centre) position \[m].
    pub neutral: [f64; 2],
    /// Initial platform position \[m] (defaults to `neutral`).
    #[serde(default)]
    pub initial: Option<[f64; 2]>,
}

impl Site {
    /// Initial position.
    pub fn initial_position(&self) -> [f64; 2] {
        self.initial.unwrap_or(self.neutral)
    }
}

/// A regular grid of turbines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridLayout {
    /// Rows (across the wind).
    pub rows: usize,
    /// Columns (along the wind).
    pub columns: usize,
    /// Spacing along x \[m].
    pub spacing_x: f64,
    /// Spacing along y \[m].
    pub spacing_y: f64,
    /// Initial surge offset of every platform \[m].
    #[serde(default)]
    pub initial_offset_x: f64,
    /// Initial sway offset of every platform \[m].
    #[serde(default)]
    pub initial_offset_y: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    grid: Option<GridLayout>,
    #[serde(default)]
    turbine: Vec<Site>,
}

/// A farm layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Sites, numbered 1.. in this order (grids: row by row, upstream first).
    pub sites: Vec<Site>,
}

impl Layout {
    /// Most turbines a layout may hold.
    pub const MAX_TURBINES: usize = 1000;

    /// The paper's 1x3 row: 7D = 882 m spacing, platforms starting 84 m downwind of neutral.
    pub fn paper_1x3() -> Self {
        Self::grid(&GridLayout {
            rows: 1,
            columns: 3,
            spacing_x: 882.0,
            spacing_y: 882.0,
            initial_offset_x: crate::reference::INITIAL_SURGE_OFFSET,
            initial_offset_y: 0.0,
        })
        .expect("valid")
    }

    /// A grid layout.
    ///
    /// # Errors
    /// Zero rows or columns, too many turbines, non-positive spacing.
    pub fn grid(g: &GridLayout) -> Result<Self, ModelError> {
        if g.rows == 0 || g.columns == 0 {
            return Err(ModelError::Parameter(format!(
                "layout: grid of {} rows x {} columns has no turbine (need rows >= 1 and columns >= 1)",
                g.rows, g.columns
            )));
        }
        let n = g.rows.saturating_mul(g.columns);
        if n > Self::MAX_TURBINES {
            return Err(ModelError::Parameter(format!(
                "layout: {n} turbines exceed the limit of {}",
                Self::MAX_TURBINES
            )));
        }
        crate::check_range("layout.grid.spacing_x", g.spacing_x, 1.0, 1e5, "m")?;
        crate::check_range("layout.grid.spacing_y", g.spacing_y, 1.0, 1e5, "m")?;
        let mut sites = Vec::with_capacity(n);
        for r in 0..g.rows {
            for c in 0..g.columns {
                let neutral = [c as f64 * g.spacing_x, r as f64 * g.spacing_y];
                sites.push(Site {
                    neutral,
                    initial: Some([
                        neutral[0] + g.initial_offset_x,
                        neutral[1] + g.initial_offset_y,
                    ]),
                });
            }
        }
        let l = Self { sites };
        l.validate(0.0)?;
        Ok(l)
    }

    /// The layout of an FMU's resources: `dir/farm.toml`, or the paper's 1x3 row when there is
    /// no folder or no such file.
    ///
    /// # Errors
    /// An unreadable or invalid farm file, named with its path.
    pub fn from_resources(dir: Option<&std::path::Path>) -> Result<Self, ModelError> {
        let Some(dir) = dir else {
            return Ok(Self::paper_1x3());
        };
        let path = dir.join(FARM_FILE);
        if !path.exists() {
            return Ok(Self::paper_1x3());
        }
        let text = std::fs::read_to_string(&path)
            .map_err(|e| ModelError::Data(format!("cannot read {}: {e}", path.display())))?;
        Self::from_toml(&text).map_err(|e| ModelError::Data(format!("{}: {e}", path.display())))
    }

    /// Parses a layout file (grid or explicit list).
    ///
    /// # Errors
    /// TOML syntax errors (with line and column), unknown keys, both or neither form, bad values.
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        let f: LayoutFile =
            toml::from_str(text).map_err(|e| ModelError::Data(format!("farm layout: {e}")))?;
        match (f.grid, f.turbine.is_empty()) {
            (Some(_), false) => Err(ModelError::Data(
                "farm layout: give either [grid] or [[turbine]] entries, not both".into(),
            )),
            (None, true) => Err(ModelError::Parameter(
                "farm layout: no turbine (need a [grid] or at least one [[turbine]])".into(),
            )),
            (Some(g), true) => Self::grid(&g),
            (None, false) => {
                if f.turbine.len() > Self::MAX_TURBINES {
                    return Err(ModelError::Parameter(format!(
                        "farm layout: {} turbines exceed the limit of {}",
                        f.turbine.len(),
                        Self::MAX_TURBINES
                    )));
                }
                let l = Self { sites: f.turbine };
                l.validate(0.0)?;
                Ok(l)
            }
        }
    }

    /// Writes the layout back as an explicit TOML list (through `toml`, so that it reads back
    /// to the same sites, bit for bit).
    pub fn to_toml(&self) -> String {
        let file = LayoutFile {
            grid: None,
            turbine: self
                .sites
                .iter()
                .map(|s| Site {
                    neutral: s.neutral,
                    initial: Some(s.initial_position()),
                })
                .collect(),
        };
        let body = toml::to_string(&file).expect("a layout of finite numbers serialises");
        format!(
            "# Farm layout: neutral (anchor-pattern centre) and initial platform positions [m], x downwind.\n\n{body}"
        )
    }

    /// Number of turbines.
    pub fn len(&self) -> usize {
        self.sites.len()
    }

    /// True when there is no turbine.
    pub fn is_empty(&self) -> bool {
        self.sites.is_empty()
    }

    /// Checks finiteness and that no two neutral positions are closer than `min_spacing` \[m].
    ///
    /// # Errors
    /// The offending turbines and distance.
    pub fn validate(&self, min_spacing: f64) -> Result<(), ModelError> {
        if self.sites.is_empty() {
            return Err(ModelError::Parameter(
                "farm layout: no turbine (N = 0, need N >= 1)".into(),
            ));
        }
        for (i, s) in self.sites.iter().enumerate() {
            let p = s.initial_position();
            if !(s
                .neutral
                .iter()
                .chain(p.iter())
                .all(|v| v.is_finite() && v.abs() < 1e6))
            {
                return Err(ModelError::Parameter(format!(
                    "farm layout: turbine {} position {:?} / {:?} is not finite or beyond 1e6 m",
                    i + 1,
                    s.neutral,
                    p
                )));
            }
        }
        // Sort by x so the pair check is O(N log N + pairs within the spacing).
        let mut idx: Vec<usize> = (0..self.sites.len()).collect();
        idx.sort_by(|a, b| self.sites[*a].neutral[0].total_cmp(&self.sites[*b].neutral[0]));
        for (k, &a) in idx.iter().enumerate() {
            for &b in &idx[k + 1..] {
                let pa = self.sites[a].neutral;
                let pb = self.sites[b].neutral;
                if pb[0] - pa[0] >= min_spacing.max(1e-9) {
                    break;
                }
                let d = (pa[0] - pb[0]).hypot(pa[1] - pb[1]);
                if d < min_spacing.max(1e-9) {
                    let (i, j) = (a.min(b) + 1, a.max(b) + 1);
                    return Err(ModelError::Parameter(format!(
                        "farm layout: turbines {i} and {j} are {d:.3} m apart (neutral positions), less than the minimum {min_spacing} m"
                    )));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_and_explicit_forms() {
        let g = Layout::from_toml("[grid]\nrows = 2\ncolumns = 3\nspacing_x = 882\nspacing_y = 500\ninitial_offset_x = 84\n").unwrap();
        assert_eq!(g.len(), 6);
        assert_eq!(g.sites[4].neutral, [882.0, 500.0]);
        assert_eq!(g.sites[4].initial_position(), [966.0, 500.0]);
        let e = Layout::from_toml("[[turbine]]\nneutral = [0, 0]\n[[turbine]]\nneutral = [882, 10]\ninitial = [900, 10]\n").unwrap();
        assert_eq!(e.len(), 2);
        let back = Layout::from_toml(&e.to_toml()).unwrap();
        for (a, b) in back.sites.iter().zip(&e.sites) {
            assert_eq!(
                (a.neutral, a.initial_position()),
                (b.neutral, b.initial_position())
            );
        }
        assert_eq!(
            Layout::paper_1x3().sites[2].initial_position(),
            [1848.0, 0.0]
        );
    }

    #[test]
    fn bad_layouts_are_named() {
        let e =
            Layout::from_toml("[grid]\nrows = 0\ncolumns = 3\nspacing_x = 882\nspacing_y = 882\n")
                .unwrap_err();
        assert!(e.to_string().contains("no turbine"), "{e}");
        let e = Layout::from_toml("").unwrap_err();
        assert!(e.to_string().contains("no turbine"), "{e}");
        let e =
            Layout::from_toml("[[turbine]]\nneutral = [0, 0]\n[[turbine]]\nneutral = [50, 0]\n")
                .unwrap();
        let e = e.validate(126.0).unwrap_err();
        assert!(
            e.to_string()
                .contains("turbines 1 and 2 are 50.000 m apart"),
            "{e}"
        );
        let e = Layout::from_toml("[[turbine]]\nneutral = [0, 0]\ncolour = 3\n").unwrap_err();
        assert!(e.to_string().contains("colour"), "{e}");
        let e = Layout::from_toml("[grid\nrows=1").unwrap_err();
        assert!(e.to_string().contains("line 1"), "{e}");
    }
}
