//! Physics as it runs: alive count, births and deaths per second, kinetic and potential
//! energy, total momentum, collisions per step and step time, plotted over simulation time so
//! that an explicit-Euler blow-up or a drifting energy shows as it happens.

use crate::worker::Sample;
use eframe::egui::Ui;
use egui_plot::{Legend, Line, Plot, PlotPoints};
use std::collections::VecDeque;

/// Most samples kept (older ones are dropped).
const KEEP: usize = 4000;

/// The recent diagnostics.
#[derive(Default)]
pub struct Plots {
    samples: VecDeque<Sample>,
}

impl Plots {
    /// Adds the worker's new samples; a jump back in time (restart, seek) starts afresh.
    pub fn extend(&mut self, new: Vec<Sample>) {
        for s in new {
            if self.samples.back().is_some_and(|b| s.time < b.time) {
                self.samples.clear();
            }
            self.samples.push_back(s);
            if self.samples.len() > KEEP {
                self.samples.pop_front();
            }
        }
    }

    /// The newest sample.
    #[must_use]
    pub fn last(&self) -> Option<&Sample> {
        self.samples.back()
    }

    /// Mean step time of the last `n` samples, seconds.
    #[must_use]
    pub fn mean_step_seconds(&self, n: usize) -> f64 {
        let k = self.samples.len().min(n);
        if k == 0 {
            return 0.0;
        }
        self.samples.iter().rev().take(k).map(|s| s.step_seconds).sum::<f64>() / k as f64
    }

    /// Forgets everything.
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    fn series(&self, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
        // Thin to about 800 points so drawing stays cheap.
        let stride = self.samples.len().div_ceil(800).max(1);
        PlotPoints::from(self.samples.iter().step_by(stride).map(|s| [s.time, f(s)]).collect::<Vec<_>>())
    }

    /// Draws the plots, three to a row.
    pub fn show(&self, ui: &mut Ui) {
        let height = 105.0;
        let width = ((ui.available_width() - 16.0) / 3.0).max(120.0);
        let plot = |id: &str| {
            Plot::new(id.to_string()).height(height).width(width).legend(Legend::default()).allow_scroll(false)
        };
        ui.horizontal(|ui| {
            plot("alive").show(ui, |p| {
                p.line(Line::new("alive", self.series(|s| s.alive as f64)));
                if self.samples.iter().any(|s| s.fire > 0) {
                    p.line(Line::new("fire particles", self.series(|s| s.fire as f64)));
                }
            });
            plot("births").show(ui, |p| {
                p.line(Line::new("births/s", self.series(|s| s.born as f64 / s.dt.max(1e-12))));
                p.line(Line::new("deaths/s", self.series(|s| s.died as f64 / s.dt.max(1e-12))));
            });
            plot("energy").show(ui, |p| {
                p.line(Line::new("kinetic J", self.series(|s| s.kinetic)));
                p.line(Line::new("potential J", self.series(|s| s.potential)));
                p.line(Line::new("total J", self.series(|s| s.kinetic + s.potential)));
            });
        });
        ui.horizontal(|ui| {
            plot("momentum").show(ui, |p| p.line(Line::new("|p| kg·m/s", self.series(|s| s.momentum.length()))));
            plot("collisions").show(ui, |p| p.line(Line::new("collisions/step", self.series(|s| s.collisions as f64))));
            plot("step").show(ui, |p| p.line(Line::new("step ms", self.series(|s| s.step_seconds * 1e3))));
        });
    }
}
