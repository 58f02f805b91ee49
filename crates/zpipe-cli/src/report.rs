//! What `zpipe render` tells the user: one JSON object on stdout, or a line (and with
//! `--stats` a table of stage times) on stderr.

use std::time::Duration;

use serde_json::json;
use zpipe::PassStats;

use crate::args::RenderArgs;

/// One timed frame.
pub struct FrameSample {
    /// Wall-clock time of the whole frame.
    pub elapsed: Duration,
    /// What the pipeline did in it.
    pub stats: PassStats,
}

/// Everything a run reports.
pub struct Report<'a> {
    pub args: &'a RenderArgs,
    pub width: u32,
    pub height: u32,
    pub threads: usize,
    pub triangles: usize,
    pub covered: usize,
    pub frames: Vec<FrameSample>,
    /// Converting the framebuffer to 8-bit output (not part of a frame).
    pub resolve: Duration,
}

/// Median, minimum and maximum in milliseconds.
struct Timings {
    median: f64,
    min: f64,
    max: f64,
}

impl Timings {
    fn of(durations: impl Iterator<Item = Duration>) -> Self {
        let mut ms: Vec<f64> = durations.map(|d| d.as_secs_f64() * 1000.0).collect();
        ms.sort_by(f64::total_cmp);
        let n = ms.len();
        let median = if n % 2 == 1 { ms[n / 2] } else { (ms[n / 2 - 1] + ms[n / 2]) * 0.5 };
        Self { median, min: ms[0], max: ms[n - 1] }
    }
}

impl Report<'_> {
    pub fn print(&self) {
        let frame = Timings::of(self.frames.iter().map(|f| f.elapsed));
        if self.args.json {
            let mut report = json!({
                "width": self.width,
                "height": self.height,
                "triangles": self.triangles,
                "frames": self.args.frames,
                "threads": self.threads,
                "lanes": zpipe::shading::real::dispatched_lanes(),
                "median_ms": frame.median,
                "min_ms": frame.min,
                "max_ms": frame.max,
                "first_ms": self.frames[0].elapsed.as_secs_f64() * 1000.0,
                "covered_pixels": self.covered,
                "output": self.args.output,
            });
            if self.args.stats {
                report["stages"] = self.stages_json();
            }
            println!("{report}");
            return;
        }
        eprintln!(
            "zpipe: wrote {} ({}×{}, {} triangles, {} pixels covered, {:.2} ms per frame, {} threads)",
            self.args.output.display(),
            self.width,
            self.height,
            self.triangles,
            self.covered,
            frame.median,
            self.threads,
        );
        if self.args.stats {
            eprint!("{}", self.stages_table());
        }
    }

    /// Median time of one stage group over the timed frames.
    fn median(&self, stage: fn(&PassStats) -> Duration) -> f64 {
        Timings::of(self.frames.iter().map(|f| stage(&f.stats))).median
    }

    fn last(&self) -> PassStats {
        self.frames.last().map_or_else(PassStats::default, |f| f.stats)
    }

    fn stages_json(&self) -> serde_json::Value {
        let s = self.last();
        json!({
            "vertex_ms": self.median(|s| s.vertex),
            "triangle_ms": self.median(|s| s.triangle),
            "raster_ms": self.median(|s| s.raster),
            "resolve_ms": self.resolve.as_secs_f64() * 1000.0,
            "vertices": s.vertices,
            "triangles_submitted": s.triangles,
            "triangles_set_up": s.set_up,
            "tile_entries": s.binned,
            "fragments": s.fragments,
        })
    }

    fn stages_table(&self) -> String {
        let s = self.last();
        let rows = [
            ("vertex processing", self.median(|s| s.vertex), format!("{} vertices", s.vertices)),
            (
                "clip, setup, binning",
                self.median(|s| s.triangle),
                format!("{} → {} triangles, {} tile entries", s.triangles, s.set_up, s.binned),
            ),
            ("raster and fragments", self.median(|s| s.raster), format!("{} fragments shaded", s.fragments)),
            ("resolve (not in a frame)", self.resolve.as_secs_f64() * 1000.0, String::new()),
        ];
        rows.iter().map(|(stage, ms, work)| format!("  {stage:<26} {ms:8.3} ms  {work}\n")).collect()
    }
}
