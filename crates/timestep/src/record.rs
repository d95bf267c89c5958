//! Channel values at the requested times, from the states a stepper
//! produces: the same rows as every response path (`railmodal_assembly`),
//! except a flying wheel's link, whose force, deflection and rise are its
//! own (force 0, the spring's deflection δ, rise `a·q − h − δ`).

use faer::Mat;
use railmodal_response::{Channel, Measure, Response, Subject};

use crate::contact::Wheels;

/// Collects the response at ascending times.
pub(crate) struct Recorder<'a> {
    times: &'a [f64],
    next: usize,
    channels: &'a [Channel],
    /// Per channel, the wheel whose flight overrides its row.
    wheel_of: Vec<Option<usize>>,
    wheels: &'a Wheels,
    values: Mat<f64>,
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(times: &'a [f64], channels: &'a [Channel], wheels: &'a Wheels) -> Self {
        let wheel_of = channels
            .iter()
            .map(|channel| match (channel.subject, channel.measure) {
                (Subject::Link(link), Measure::Force | Measure::Deflection | Measure::Rise) => {
                    wheels.list.iter().position(|wheel| wheel.link == link)
                }
                _ => None,
            })
            .collect();
        Recorder {
            times,
            next: 0,
            channels,
            wheel_of,
            wheels,
            values: Mat::zeros(times.len(), channels.len()),
        }
    }

    /// The next time still to record, if any.
    pub(crate) fn next_time(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// Records the state at the next time: `flying` and `deflection` (δ of
    /// the flying wheels) per wheel.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn record(
        &mut self,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        h: &[f64],
        rate: &[f64],
        flying: &[bool],
        deflection: &[f64],
    ) {
        for (c, channel) in self.channels.iter().enumerate() {
            self.values[(self.next, c)] = match self.wheel_of[c] {
                Some(w) if flying[w] => match channel.measure {
                    Measure::Force => 0.0,
                    Measure::Deflection => deflection[w],
                    // Never below the rail: a negative rise in flight is
                    // the rounding of a difference near touchdown.
                    _ => self.wheels.list[w].rise(q, h, deflection[w]).max(0.0),
                },
                _ => channel.row.apply(q, v, a, h, rate),
            };
        }
        self.next += 1;
    }

    pub(crate) fn finish(self) -> Response {
        Response { times: self.times.to_vec(), channels: self.channels.to_vec(), values: self.values }
    }
}
