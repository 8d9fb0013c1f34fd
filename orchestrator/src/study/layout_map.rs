//! The layout map of a study: the farm's steady wakes (the optimiser's model, in the mean free
//! stream) before (every platform at rest with zero yaw) and after repositioning (the wind farm
//! controller's yaws), with each platform's neutral position, start and target.

use super::StudyError;
use crate::optimize::Setpoints;
use crate::plot::PlotError;
use layout_control::Episode;
use plant_model::Layout;
use plotters::prelude::*;
use std::path::Path;

/// Grid points across the larger side of the map.
const POINTS: f64 = 320.0;

/// Draws the map into `path`.
///
/// # Errors
/// A steady state that cannot be solved, or a drawing failure.
pub(super) fn layout_map(
    path: &Path,
    layout: &Layout,
    episode: &Episode,
    sp: &Setpoints,
) -> Result<(), StudyError> {
    let n = layout.len();
    let before = episode
        .steady_model(&vec![0.0; n])
        .map_err(|e| StudyError::Option(format!("layout map: {e}")))?;
    let yaw: Vec<f64> = sp.yaw_deg.iter().map(|g| g.to_radians()).collect();
    let after = episode
        .steady_model(&yaw)
        .map_err(|e| StudyError::Option(format!("layout map: {e}")))?;
    let d = plant_model::TurbineType::nrel_5mw_oc4().rotor.diameter;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (i, s) in layout.sites.iter().enumerate() {
        for p in [s.neutral, [sp.target_x[i], sp.target_y[i]]] {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
    }
    let (x0, x1, y0, y1) = (x0 - 3.0 * d, x1 + 8.0 * d, y0 - 3.0 * d, y1 + 3.0 * d);
    let spacing = (x1 - x0).max(y1 - y0) / POINTS;
    let free = episode.wind;
    let (lo, hi) = ((free - 6.0).max(0.0), free + 0.5);
    let e = PlotError::draw(path);
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.25, 1.5);
    let panel_h = (1240.0 * aspect + 90.0).round() as u32;
    let root = BitMapBackend::new(path, (1400, 2 * panel_h + 60)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root
        .titled(
            &format!(
                "{n} turbines: steady wakes at {free:.1} m/s, {:.1} deg (the optimiser's model)",
                episode.direction.to_degrees() + 0.0
            ),
            ("sans-serif", 28),
        )
        .map_err(|x| e(&x))?;
    let (body, bar) = root.split_horizontally(1300);
    let label_turbines = n <= 40;
    for (area, (caption, model, moved)) in body.split_evenly((2, 1)).iter().zip([
        ("before: static farm, zero yaw", &before, false),
        (
            "after: the wind farm controller's yaws and targets (arrows from the start)",
            &after,
            true,
        ),
    ]) {
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x [m] (downwind)")
            .y_desc("y [m]")
            .draw()
            .map_err(|x| e(&x))?;
        let nx = ((x1 - x0) / spacing).ceil() as usize;
        let ny = ((y1 - y0) / spacing).ceil() as usize;
        let h = 0.5 * spacing;
        let mut cells = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for k in 0..nx {
                let (x, y) = (
                    x0 + (k as f64 + 0.5) * spacing,
                    y0 + (j as f64 + 0.5) * spacing,
                );
                let [u, v] = model.velocity_at(x, y);
                cells.push((x, y, u.hypot(v)));
            }
        }
        chart
            .draw_series(cells.iter().map(|(x, y, s)| {
                Rectangle::new(
                    [(x - h, y - h), (x + h, y + h)],
                    crate::reproduce::figures::color_map(*s, lo, hi).filled(),
                )
            }))
            .map_err(|x| e(&x))?;
        for (i, (site, o)) in layout.sites.iter().zip(model.all_outputs()).enumerate() {
            // Neutral position: a small cross.
            let c = site.neutral;
            chart
                .draw_series(std::iter::once(Cross::new(
                    (c[0], c[1]),
                    5,
                    WHITE.stroke_width(2),
                )))
                .map_err(|x| e(&x))?;
            let g = if moved {
                sp.yaw_deg[i].to_radians()
            } else {
                0.0
            };
            let p = o.position;
            let r = 0.5 * d;
            if moved {
                let s = site.initial_position();
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(s[0], s[1]), (p[0], p[1])],
                        WHITE.stroke_width(2),
                    )))
                    .map_err(|x| e(&x))?;
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![
                        (p[0] + r * g.sin(), p[1] - r * g.cos()),
                        (p[0] - r * g.sin(), p[1] + r * g.cos()),
                    ],
                    BLACK.stroke_width(4),
                )))
                .map_err(|x| e(&x))?;
            if label_turbines {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{}", i + 1),
                        (p[0] - 0.6 * d, p[1] + 0.9 * d),
                        ("sans-serif", 16).into_font().color(&BLACK),
                    )))
                    .map_err(|x| e(&x))?;
            }
        }
    }
    crate::reproduce::figures::speed_bar(path, &bar, lo, hi)?;
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
