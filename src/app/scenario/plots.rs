//! The plots of a run: the plotted wheelset's normal force, contact ellipse and peak
//! pressure, and every wheelset's track shift force, against the distance run.

use std::path::Path;

use super::run::PlotRow;
use super::{Scenario, ScenarioError};
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::OutputError;

/// Every wheelset's name and track shift force points (distance \[m\], ΣY \[N\]), with
/// Prud'homme's limit \[N\].
pub(super) type ShiftSeries<'a> = (&'a [String], &'a [Vec<(f64, f64)>], f64);

impl Scenario {
    /// Every plot of a run, on two threads (two cores: the plotted wheelset's three here, the
    /// track shift forces and the shakedown map beside them): `wheelset` and its plot rows,
    /// every wheelset's name and track shift force points with Prud'homme's limit \[N\], and
    /// the patches' points on the shakedown map.
    pub(super) fn draw_plots(
        &self,
        out_dir: &Path,
        (wheelset, plot): (&str, &[Vec<PlotRow>; 2]),
        (names, shift, prud_homme_n): ShiftSeries<'_>,
        rcf_points: &[(f64, f64)],
    ) -> Result<(), ScenarioError> {
        let title = format!(
            "{}: every wheel's patches on the shakedown map (rail steel), {:.0} km/h",
            self.name, self.spec.speed_kmh
        );
        std::thread::scope(|scope| {
            let others = scope.spawn(|| {
                self.shift_plot(out_dir, names, shift, prud_homme_n)?;
                crate::app::output::subsurface_plot::shakedown_map(
                    &out_dir.join("shakedown_map.png"),
                    &title,
                    rcf_points,
                )
                .map_err(ScenarioError::from)
            });
            let mine = self.plots(out_dir, wheelset, plot);
            let theirs = others.join().unwrap_or_else(|_| {
                Err(ScenarioError::from(OutputError::Plot {
                    file: out_dir.join("track_shift_force.png").display().to_string(),
                    message: "the plotting thread panicked".into(),
                }))
            });
            mine.and(theirs)
        })
    }

    /// `track_shift_force.png`: ΣY of every wheelset against the distance run, with
    /// Prud'homme's limit.
    pub(super) fn shift_plot(
        &self,
        out_dir: &Path,
        names: &[String],
        shift: &[Vec<(f64, f64)>],
        limit_n: f64,
    ) -> Result<(), ScenarioError> {
        let kn: Vec<Vec<(f64, f64)>> = shift
            .iter()
            .map(|v| v.iter().map(|&(d, f)| (d, f * 1e-3)).collect())
            .collect();
        let end = kn.iter().flatten().map(|p| p.0).fold(0.0, f64::max);
        let line = [(0.0, limit_n * 1e-3), (end, limit_n * 1e-3)];
        let mut series: Vec<Series> = names
            .iter()
            .zip(&kn)
            .map(|(n, p)| Series {
                label: n.as_str(),
                points: p,
            })
            .collect();
        series.push(Series {
            label: "Prud'homme 10 kN + P/3",
            points: &line,
        });
        line_chart(
            &out_dir.join("track_shift_force.png"),
            &format!(
                "{}: track shift force, {:.0} km/h",
                self.name, self.spec.speed_kmh
            ),
            "distance run [m]",
            "ΣY towards the outer rail [kN]",
            &series,
        )?;
        Ok(())
    }

    pub(super) fn plots(
        &self,
        out_dir: &Path,
        wheelset: &str,
        plot: &[Vec<PlotRow>; 2],
    ) -> Result<(), ScenarioError> {
        let col = |k: usize, c: usize, scale: f64| -> Vec<(f64, f64)> {
            plot[k].iter().map(|r| (r[0], r[c] * scale)).collect()
        };
        let title = |what: &str| {
            format!(
                "{}: {what}, {wheelset}, {:.0} km/h",
                self.name, self.spec.speed_kmh
            )
        };
        let (nl, nr) = (col(0, 1, 1e-3), col(1, 1, 1e-3));
        line_chart(
            &out_dir.join("normal_force.png"),
            &title("normal force"),
            "distance run [m]",
            "normal force [kN]",
            &[
                Series {
                    label: "left wheel",
                    points: &nl,
                },
                Series {
                    label: "right wheel",
                    points: &nr,
                },
            ],
        )?;
        let (al, bl, ar, br) = (
            col(0, 2, 1e3),
            col(0, 3, 1e3),
            col(1, 2, 1e3),
            col(1, 3, 1e3),
        );
        line_chart(
            &out_dir.join("contact_ellipse.png"),
            &title("contact ellipse semi-axes"),
            "distance run [m]",
            "semi-axis [mm]",
            &[
                Series {
                    label: "a, left (rolling direction)",
                    points: &al,
                },
                Series {
                    label: "b, left (lateral)",
                    points: &bl,
                },
                Series {
                    label: "a, right",
                    points: &ar,
                },
                Series {
                    label: "b, right",
                    points: &br,
                },
            ],
        )?;
        let (pl, pr) = (col(0, 4, 1e-6), col(1, 4, 1e-6));
        line_chart(
            &out_dir.join("peak_pressure.png"),
            &title("Hertz peak pressure"),
            "distance run [m]",
            "p0 [MPa]",
            &[
                Series {
                    label: "left wheel",
                    points: &pl,
                },
                Series {
                    label: "right wheel",
                    points: &pr,
                },
            ],
        )?;
        Ok(())
    }
}
