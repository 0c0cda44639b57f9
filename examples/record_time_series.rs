//! An observer of one's own: the engine hands every segment of the solution (a stretch of
//! constant stiffness and contact) to it, and this one samples the stage-I mesh velocity `u1'`
//! on a uniform grid and counts the contact regions it meets.
//!
//! `cargo run --release --example record_time_series`

use gearphase::solve::{Observer, Segment, Simulation};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings};

/// `u1'` every `1 / per_cycle` stage-I mesh cycles, and the segments seen.
struct Velocity {
    per_cycle: f64,
    next: u64,
    samples: Vec<(f64, f64)>,
    segments: usize,
}

impl Observer for Velocity {
    fn segment(&mut self, seg: &dyn Segment) {
        self.segments += 1;
        loop {
            let c = self.next as f64 / self.per_cycle;
            if c > seg.end() {
                break;
            }
            if c >= seg.start() {
                self.samples.push((c, seg.state_at(c)[3]));
            }
            self.next += 1;
        }
    }
}

fn main() -> gearphase::Result<()> {
    let model = Model::new(&GearTrainParams::preset("ratio1")?)?;
    let op = OperatingPoint::new(0.6, 0.0);
    let mut sim = Simulation::new(&model, op, &SolveSettings::default())?;
    // settle first, then watch two mesh cycles
    sim.advance_to(300.0, None)?;
    let mut obs = Velocity {
        per_cycle: 16.0,
        next: 300 * 16,
        samples: Vec::new(),
        segments: 0,
    };
    sim.advance_to(302.0, Some(&mut obs))?;

    println!("{} segments in two mesh cycles", obs.segments);
    println!("cycle     u1'");
    for (c, v) in &obs.samples {
        println!("{c:<9.4} {v:+.5}");
    }
    Ok(())
}
