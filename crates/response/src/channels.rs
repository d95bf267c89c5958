//! Response channels and the response type shared by both time-response
//! paths (the closed form in `railmodal-duhamel`, the stepper in
//! `railmodal-timestep`), so that any two responses compare channel by
//! channel.
//!
//! Every channel is linear in the DOF displacements, velocities and
//! accelerations and in the rail heights and their rates, plus a constant
//! (the static preload of a link force): a [`ChannelRow`]. A response path
//! computes `q, q', q'', h, h'` its own way and applies the rows.

use faer::Mat;
use railmodal_model::{DofKind, Model};

use railmodal_assembly::{Numeric, StaticEquilibrium, link_deflection_row, sensor_rail_column, sensor_row};

/// What a channel measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Measure {
    /// Displacement of a DOF or a sensor point from static equilibrium.
    Displacement,
    /// Its first time derivative.
    Velocity,
    /// Its second time derivative.
    Acceleration,
    /// The deflection `u_upper − u_lower` of a link from static equilibrium.
    Deflection,
    /// The total compressive force of a link (static preload + dynamic),
    /// without the impulse a damper passes at a jump of the track height.
    Force,
    /// A rail link's wheel's rise above its rail (m): zero in contact, and
    /// always zero in the linear model, whose wheels never leave the rail.
    Rise,
    /// The rail's height under a rail link (m): the track input itself.
    Height,
}

impl Measure {
    /// Every measure, in channel order.
    pub const ALL: [Measure; 7] = [
        Measure::Displacement,
        Measure::Velocity,
        Measure::Acceleration,
        Measure::Deflection,
        Measure::Force,
        Measure::Rise,
        Measure::Height,
    ];

    /// The lower-case name used in channel names and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Measure::Displacement => "displacement",
            Measure::Velocity => "velocity",
            Measure::Acceleration => "acceleration",
            Measure::Deflection => "deflection",
            Measure::Force => "force",
            Measure::Rise => "rise",
            Measure::Height => "height",
        }
    }
}

/// What a channel belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subject {
    /// A generalised coordinate, by index into the DOFs.
    Dof(usize),
    /// A sensor point, by index into [`Model::sensors`].
    Sensor(usize),
    /// A link, by index into [`Model::links`].
    Link(usize),
}

/// A channel `y = displacement·q + velocity·q' + acceleration·q'' + input·h
/// + input_rate·h' + constant`.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelRow {
    /// Coefficients of q (n).
    pub displacement: Vec<f64>,
    /// Coefficients of q' (n).
    pub velocity: Vec<f64>,
    /// Coefficients of q'' (n).
    pub acceleration: Vec<f64>,
    /// Coefficients of the rail heights h (r).
    pub input: Vec<f64>,
    /// Coefficients of the rail height rates h' (r).
    pub input_rate: Vec<f64>,
    /// Coefficients of the rail heights' second derivatives h'' (r): a
    /// rail-relative sensor's acceleration. A piecewise-linear track has
    /// h'' = 0 between its breakpoints, so the time responses never use
    /// it; a harmonic track's frequency response does (h'' = −ω² h).
    pub input_acceleration: Vec<f64>,
    /// The constant part (a link's static force).
    pub constant: f64,
}

impl ChannelRow {
    /// The row of a channel that is identically zero.
    pub fn zero(n: usize, r: usize) -> Self {
        ChannelRow {
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            input: vec![0.0; r],
            input_rate: vec![0.0; r],
            input_acceleration: vec![0.0; r],
            constant: 0.0,
        }
    }

    /// The channel's value for the given state and inputs.
    pub fn apply(&self, q: &[f64], velocity: &[f64], acceleration: &[f64], h: &[f64], rate: &[f64]) -> f64 {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        dot(&self.displacement, q)
            + dot(&self.velocity, velocity)
            + dot(&self.acceleration, acceleration)
            + dot(&self.input, h)
            + dot(&self.input_rate, rate)
            + self.constant
    }
}

/// One output channel of a time response.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The column name: a DOF or sensor name for a displacement, a link name
    /// with `:deflection` or `:force`, a DOF or sensor name with
    /// `:velocity` or `:acceleration`.
    pub name: String,
    /// What it measures.
    pub measure: Measure,
    /// What it belongs to.
    pub subject: Subject,
    /// SI unit: m, rad, m/s, rad/s, m/s², rad/s², N.
    pub unit: &'static str,
    /// The linear map that computes it.
    pub row: ChannelRow,
}

/// Every channel of `model`, in the order: DOF displacements, velocities and
/// accelerations; sensor displacements, velocities and accelerations; link
/// deflections; link forces; rail links' wheel rises; the rail heights under
/// the rail links. The first n are the
/// contract's CSV columns.
///
/// The rows are the linear model's, in which every wheel stays on its rail
/// (a rise is then identically zero); the one-sided response changes the
/// rows of a flying wheel's link itself. A link's deflection is its spring's
/// (the upper end's displacement minus the lower end's: the wheel's, which
/// is the rail's in contact). `statics` gives each link force its preload.
pub fn channels(model: &Model, statics: &StaticEquilibrium) -> Vec<Channel> {
    channel_list(model, &|link| statics.links[link].force)
}

/// The channels of [`channels`] without a static part: each link force is
/// its dynamic part `−(k δ + b δ')` (constant 0), as a frequency response
/// measures it. Needs no static equilibrium.
pub fn dynamic_channels(model: &Model) -> Vec<Channel> {
    channel_list(model, &|_| 0.0)
}

/// Every channel, each link force with the constant `preload(link)`.
fn channel_list(model: &Model, preload: &dyn Fn(usize) -> f64) -> Vec<Channel> {
    let n = model.dofs.len();
    let r = model.inputs.len();
    let quantities = Numeric::new(model);
    let unit = |kind: DofKind, measure: Measure| match (kind, measure) {
        (DofKind::Bounce, Measure::Displacement) => "m",
        (DofKind::Bounce, Measure::Velocity) => "m/s",
        (DofKind::Bounce, _) => "m/s²",
        (_, Measure::Displacement) => "rad",
        (_, Measure::Velocity) => "rad/s",
        _ => "rad/s²",
    };
    let motion = [Measure::Displacement, Measure::Velocity, Measure::Acceleration];
    let suffixed = |name: &str, measure: Measure| match measure {
        Measure::Displacement => name.to_owned(),
        other => format!("{name}:{}", other.as_str()),
    };
    let place = |row: &mut ChannelRow, measure: Measure, coefficients: &[f64]| {
        let target = match measure {
            Measure::Displacement => &mut row.displacement,
            Measure::Velocity => &mut row.velocity,
            _ => &mut row.acceleration,
        };
        target.copy_from_slice(coefficients);
    };

    let mut list = Vec::new();
    let names = model.dof_names();
    for measure in motion {
        for (index, dof) in model.dofs.iter().enumerate() {
            let mut row = ChannelRow::zero(n, r);
            let mut unit_vector = vec![0.0; n];
            unit_vector[index] = 1.0;
            place(&mut row, measure, &unit_vector);
            list.push(Channel {
                name: suffixed(&names[index], measure),
                measure,
                subject: Subject::Dof(index),
                unit: unit(dof.kind, measure),
                row,
            });
        }
    }
    for measure in motion {
        for (index, sensor) in model.sensors.iter().enumerate() {
            let mut row = ChannelRow::zero(n, r);
            place(&mut row, measure, &sensor_row(model, &quantities, index));
            // Relative to a rail: minus its height, rate or second
            // derivative under the rail link at that x.
            if let Some(column) = sensor_rail_column(model, index) {
                match measure {
                    Measure::Displacement => row.input[column] = -1.0,
                    Measure::Velocity => row.input_rate[column] = -1.0,
                    Measure::Acceleration => row.input_acceleration[column] = -1.0,
                    _ => {}
                }
            }
            list.push(Channel {
                name: suffixed(&sensor.name, measure),
                measure,
                subject: Subject::Sensor(index),
                unit: unit(DofKind::Bounce, measure),
                row,
            });
        }
    }
    for measure in [Measure::Deflection, Measure::Force] {
        for (index, link) in model.links.iter().enumerate() {
            let deflection = link_deflection_row(model, &quantities, index);
            let mut row = ChannelRow::zero(n, r);
            match measure {
                Measure::Deflection => {
                    row.displacement = deflection.dofs;
                    row.input = deflection.inputs;
                }
                _ => {
                    // N = −(k δ + b δ') + N_static, positive in compression.
                    let (k, b) = (link.stiffness.value, link.damping.value);
                    row.displacement = deflection.dofs.iter().map(|a| -k * a).collect();
                    row.velocity = deflection.dofs.iter().map(|a| -b * a).collect();
                    row.input = deflection.inputs.iter().map(|a| -k * a).collect();
                    row.input_rate = deflection.inputs.iter().map(|a| -b * a).collect();
                    row.constant = preload(index);
                }
            }
            list.push(Channel {
                name: format!("{}:{}", link.name, measure.as_str()),
                measure,
                subject: Subject::Link(index),
                unit: if measure == Measure::Force { "N" } else { "m" },
                row,
            });
        }
    }
    for index in model.rail_links() {
        list.push(Channel {
            name: format!("{}:{}", model.links[index].name, Measure::Rise.as_str()),
            measure: Measure::Rise,
            subject: Subject::Link(index),
            unit: "m",
            row: ChannelRow::zero(n, r),
        });
    }
    for (column, index) in model.rail_links().into_iter().enumerate() {
        let mut row = ChannelRow::zero(n, r);
        row.input[column] = 1.0;
        list.push(Channel {
            name: format!("{}:{}", model.links[index].name, Measure::Height.as_str()),
            measure: Measure::Height,
            subject: Subject::Link(index),
            unit: "m",
            row,
        });
    }
    list
}

/// A time response: channel values at a list of times.
#[derive(Clone, Debug)]
pub struct Response {
    /// The times, s.
    pub times: Vec<f64>,
    /// The channels, one column of `values` each.
    pub channels: Vec<Channel>,
    /// `values[(sample, channel)]`.
    pub values: Mat<f64>,
}

impl Response {
    /// The samples of channel `index`.
    pub fn channel(&self, index: usize) -> &[f64] {
        let column = self.values.col(index);
        match column.try_as_col_major() {
            Some(column) => column.as_slice(),
            None => unreachable!("faer stores the columns of an owned matrix contiguously"),
        }
    }

    /// The index of the channel called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|channel| channel.name == name)
    }

    /// Each channel's largest difference from `other` (the same channels at
    /// the same times, from another path), absolute and relative to this
    /// response's peak of the channel — floored at [`PEAK_FLOOR`] of the
    /// largest peak of the same measure and unit, because a channel that is
    /// zero by symmetry (a symmetric wagon's bogie roll on symmetric wedges)
    /// holds only rounding on both paths, whose ratio means nothing; and at
    /// [`MEASURE_FLOOR`] of the largest peak of the same measure in any
    /// unit, for the same reason when every channel of a unit is rounding.
    ///
    /// # Panics
    /// If the two responses do not have the same shape.
    pub fn compare(&self, other: &Response) -> Vec<ChannelDifference> {
        self.compare_within(other, 0.0)
    }

    /// [`Response::compare`], with each velocity, acceleration, deflection
    /// and rise also floored at [`MEASURE_FLOOR`] of the motion's own scale
    /// for it: the largest displacement of the same kind (m or rad), times
    /// `fastest` (the largest |λ| of the modes, 1/s) or its square for the
    /// derivatives (`fastest` = 0 adds no floor). A vehicle at rest
    /// on a constant cant has velocities, accelerations and deflections that
    /// are rounding on both paths; judged against each other they gave a
    /// relative difference of 7024 (regression), judged against what such
    /// a motion could move they are 10⁻⁷.
    ///
    /// # Panics
    /// If the two responses do not have the same shape.
    pub fn compare_within(&self, other: &Response, fastest: f64) -> Vec<ChannelDifference> {
        assert_eq!(self.values.shape(), other.values.shape(), "responses of different shapes");
        let peaks: Vec<f64> = (0..self.channels.len())
            .map(|c| self.channel(c).iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .collect();
        (0..self.channels.len())
            .map(|c| {
                let channel = &self.channels[c];
                let family = (0..self.channels.len())
                    .filter(|&o| {
                        self.channels[o].measure == channel.measure && self.channels[o].unit == channel.unit
                    })
                    .map(|o| peaks[o])
                    .fold(0.0f64, f64::max);
                let measure = (0..self.channels.len())
                    .filter(|&o| self.channels[o].measure == channel.measure)
                    .map(|o| peaks[o])
                    .fold(0.0f64, f64::max);
                let (derivative, displacement_unit) = match (channel.measure, channel.unit) {
                    (Measure::Velocity, "m/s") => (fastest, "m"),
                    (Measure::Velocity, _) => (fastest, "rad"),
                    (Measure::Acceleration, "m/s²") => (fastest * fastest, "m"),
                    (Measure::Acceleration, _) => (fastest * fastest, "rad"),
                    // A spring's deflection and a wheel's rise are lengths
                    // of the same motion.
                    (Measure::Deflection | Measure::Rise, _) if fastest > 0.0 => (1.0, "m"),
                    _ => (0.0, ""),
                };
                let motion = (0..self.channels.len())
                    .filter(|&o| {
                        self.channels[o].measure == Measure::Displacement
                            && self.channels[o].unit == displacement_unit
                    })
                    .map(|o| peaks[o])
                    .fold(0.0f64, f64::max);
                let reference = peaks[c]
                    .max(PEAK_FLOOR * family)
                    .max(MEASURE_FLOOR * measure)
                    .max(MEASURE_FLOOR * motion * derivative);
                let (mut max_abs, mut time) = (0.0f64, self.times.first().copied().unwrap_or(0.0));
                for (s, (x, y)) in self.channel(c).iter().zip(other.channel(c)).enumerate() {
                    let difference = (x - y).abs();
                    if difference > max_abs || difference.is_nan() {
                        (max_abs, time) = (difference, self.times[s]);
                    }
                }
                ChannelDifference {
                    channel: c,
                    peak: peaks[c],
                    max_abs,
                    max_relative: if reference > 0.0 { max_abs / reference } else { max_abs },
                    time,
                }
            })
            .collect()
    }
}

/// A channel this many times smaller than the largest of its measure and
/// unit is compared against that fraction of the largest (see
/// [`Response::compare`]).
pub const PEAK_FLOOR: f64 = 1e-3;

/// A channel this many times smaller than the largest of its measure in
/// any unit (a roll rate beside the bounce rates) is compared against that
/// fraction of the largest: a DOF that no input reaches (zero by the
/// model's structure) holds only rounding of the whole response, about
/// 10⁻¹³ of it in the closed form's modal expansion and exactly zero in the
/// stepper, whose ratio means nothing either.
pub const MEASURE_FLOOR: f64 = 1e-5;

/// How far one channel of two responses differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelDifference {
    /// The channel's index.
    pub channel: usize,
    /// The reference response's peak |value|.
    pub peak: f64,
    /// The largest |difference|.
    pub max_abs: f64,
    /// That relative to the (floored) peak; NaN anywhere makes it NaN.
    pub max_relative: f64,
    /// When the largest difference occurs.
    pub time: f64,
}
