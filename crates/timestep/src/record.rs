//! Channel values at the requested times, from the states a stepper
//! produces: the same rows as every response path (`railmodal_assembly`).

use faer::Mat;
use railmodal_assembly::{Channel, Response};

/// Collects the response at ascending times.
pub(crate) struct Recorder<'a> {
    times: &'a [f64],
    next: usize,
    channels: &'a [Channel],
    values: Mat<f64>,
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(times: &'a [f64], channels: &'a [Channel]) -> Self {
        Recorder { times, next: 0, channels, values: Mat::zeros(times.len(), channels.len()) }
    }

    /// The next time still to record, if any.
    pub(crate) fn next_time(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// Records the state at the next time.
    pub(crate) fn record(&mut self, q: &[f64], v: &[f64], a: &[f64], h: &[f64], rate: &[f64]) {
        for (c, channel) in self.channels.iter().enumerate() {
            self.values[(self.next, c)] = channel.row.apply(q, v, a, h, rate);
        }
        self.next += 1;
    }

    pub(crate) fn finish(self) -> Response {
        Response { times: self.times.to_vec(), channels: self.channels.to_vec(), values: self.values }
    }
}
