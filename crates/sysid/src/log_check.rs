//! Can a flight log be identified? Checks made before any estimate, on plain arrays (the
//! caller reads the log; this module does no I/O):
//!
//! 1. armed segments, where `vehicle_status.arming_state == 2` (PX4's `ARMING_STATE_ARMED`);
//! 2. airborne segments, where `vehicle_land_detected.landed == 0` (when the log has no
//!    land detector the armed segments are used and the result says so);
//! 3. the longest armed and airborne segment, long enough for the lowest frequency:
//!    `T ≥ n_p · 2π/ω_min` with `n_p = 4` periods (windows of at most half the record
//!    holding two periods each, Tischler & Remple ch. 7; [`crate::record::check_duration`]);
//! 4. excitation of the input there ([`excitation`]): the RMS of the detrended input against
//!    a noise level from its second differences, and the share of its power inside the
//!    analysed band;
//! 5. after the estimate, a coherent band of at least an octave ([`coherent_octave`]).
//!
//! A state topic holds its value from one message until the next; the last value holds to
//! the end of the data span the caller passes (the span of the periodic topics, since a
//! logged text message can be stamped far later than the recording).

use crate::SysidError;
use crate::freq::{FrfEstimate, Segment, window_spectra};

/// PX4's `vehicle_status.arming_state` value for armed (`ARMING_STATE_ARMED = 2`).
pub const ARMING_STATE_ARMED: f64 = 2.0;

/// Periods of the lowest frequency a segment must hold (two per window, windows at most
/// half the record; Tischler & Remple ch. 7).
pub const PERIODS_PER_RECORD: f64 = 4.0;

/// A sampled state: message times `t_s` \[s\] and values, with the name used in messages
/// (e.g. `vehicle_status.arming_state`).
#[derive(Debug, Clone, Copy)]
pub struct StateSeries<'a> {
    /// `topic.field`, for messages.
    pub name: &'a str,
    /// Message times \[s\], increasing.
    pub t_s: &'a [f64],
    /// One value per time.
    pub value: &'a [f64],
}

/// A time interval `[start_s, end_s]` \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Start \[s\].
    pub start_s: f64,
    /// End \[s\].
    pub end_s: f64,
}

impl Interval {
    /// Length `end − start` \[s\].
    #[must_use]
    pub fn len_s(&self) -> f64 {
        self.end_s - self.start_s
    }

    fn intersect(self, other: Self) -> Option<Self> {
        let (a, b) = (self.start_s.max(other.start_s), self.end_s.min(other.end_s));
        (b > a).then_some(Self {
            start_s: a,
            end_s: b,
        })
    }
}

/// The segment chosen for identification.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightSegment {
    /// The longest armed (and airborne, when known) interval.
    pub interval: Interval,
    /// Whether a land detector was in the log (otherwise armed only).
    pub airborne_known: bool,
    /// Armed intervals found.
    pub armed: Vec<Interval>,
}

/// Intervals where `pred(value)` holds, each from the message that starts it to the
/// message that ends it (or `span.end_s`), clipped to `span`.
#[must_use]
pub fn intervals_where(
    s: &StateSeries<'_>,
    span: Interval,
    pred: impl Fn(f64) -> bool,
) -> Vec<Interval> {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (&t, &v) in s.t_s.iter().zip(s.value) {
        match (pred(v), start) {
            (true, None) => start = Some(t),
            (false, Some(a)) => {
                out.push(Interval {
                    start_s: a,
                    end_s: t,
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push(Interval {
            start_s: a,
            end_s: span.end_s,
        });
    }
    out.into_iter().filter_map(|i| i.intersect(span)).collect()
}

/// Values taken by a state series, for messages (`1` or `1, 3`).
fn values_seen(s: &StateSeries<'_>) -> String {
    let mut v: Vec<f64> = s.value.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Steps 1–3 of the module documentation: the longest armed and airborne interval within
/// `span` (the periodic topics' data span). `omega_min_rad_s` is the lowest frequency to
/// identify; `None` skips the length check (the caller derives it from the segment).
///
/// # Errors
/// [`SysidError::Invalid`] with field `log` and the reason: no arming topic, never armed
/// (naming the values seen and the span), never airborne while armed, or a segment shorter
/// than [`PERIODS_PER_RECORD`] periods of `omega_min_rad_s`.
pub fn flight_segment(
    arming: Option<&StateSeries<'_>>,
    landed: Option<&StateSeries<'_>>,
    span: Interval,
    omega_min_rad_s: Option<f64>,
) -> Result<FlightSegment, SysidError> {
    let refuse = |m: String| SysidError::invalid("log", m);
    let Some(arming) = arming else {
        return Err(refuse(
            "no vehicle_status.arming_state: cannot tell when the vehicle was armed".into(),
        ));
    };
    let armed = intervals_where(arming, span, |v| v == ARMING_STATE_ARMED);
    if armed.is_empty() {
        return Err(refuse(format!(
            "never armed ({} is {} throughout {:.1} s): no flight to identify",
            arming.name,
            values_seen(arming),
            span.len_s()
        )));
    }
    let candidates: Vec<Interval> = match landed {
        Some(l) => {
            let air = intervals_where(l, span, |v| v == 0.0);
            let both: Vec<Interval> = armed
                .iter()
                .flat_map(|a| air.iter().filter_map(move |b| a.intersect(*b)))
                .collect();
            if both.is_empty() {
                let total: f64 = armed.iter().map(Interval::len_s).sum();
                return Err(refuse(format!(
                    "armed for {total:.1} s but never airborne ({} is never 0 while armed): no flight to identify",
                    l.name
                )));
            }
            both
        }
        None => armed.clone(),
    };
    let Some(best) = candidates
        .iter()
        .copied()
        .max_by(|a, b| a.len_s().total_cmp(&b.len_s()))
    else {
        return Err(refuse("no flight segment".into()));
    };
    if let Some(w) = omega_min_rad_s {
        crate::error::positive("omega_min_rad_s", w)?;
        let needed = PERIODS_PER_RECORD * std::f64::consts::TAU / w;
        if best.len_s() < needed {
            return Err(refuse(format!(
                "the longest {} segment is {:.3} s ({:.3}–{:.3} s), too short for the lowest frequency {w} rad/s, which needs {needed:.1} s ({PERIODS_PER_RECORD} periods)",
                if landed.is_some() {
                    "armed and airborne"
                } else {
                    "armed"
                },
                best.len_s(),
                best.start_s,
                best.end_s
            )));
        }
    }
    Ok(FlightSegment {
        interval: best,
        airborne_known: landed.is_some(),
        armed,
    })
}

/// The lowest frequency a segment of `len_s` seconds resolves, `ω_min = n_p·2π/T`
/// ([`PERIODS_PER_RECORD`]), when it leaves at least an octave below `omega_max_rad_s`.
///
/// # Errors
/// [`SysidError::Invalid`] with field `log` when `2 ω_min > ω_max`, naming `what` (e.g.
/// `armed and airborne segment 22.674–23.822 s`).
pub fn lowest_frequency(what: &str, len_s: f64, omega_max_rad_s: f64) -> Result<f64, SysidError> {
    crate::error::positive("segment length", len_s)?;
    let w = PERIODS_PER_RECORD * std::f64::consts::TAU / len_s;
    if 2.0 * w > omega_max_rad_s {
        return Err(SysidError::invalid(
            "log",
            format!(
                "the {what} lasts {len_s:.3} s, too short for the lowest frequency: it resolves {w:.3} rad/s at best ({PERIODS_PER_RECORD} periods), less than an octave below {omega_max_rad_s:.3} rad/s"
            ),
        ));
    }
    Ok(w)
}

/// How much the input moves (step 4 of the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    /// RMS of the linearly detrended input.
    pub rms: f64,
    /// Noise level `σ_n = rms(Δ²u)/√6` (for white noise the second difference has variance
    /// `6σ²`; a smooth excitation contributes little to it).
    pub noise: f64,
    /// `rms/noise` (the noise floored at 1e-12 of `max |u|`).
    pub snr: f64,
    /// Share of the detrended input's power between `ω_min` and `ω_max`.
    pub band_fraction: f64,
}

/// Minimum [`Excitation::snr`] accepted.
pub const MIN_SNR: f64 = 3.0;
/// Minimum [`Excitation::band_fraction`] accepted.
pub const MIN_BAND_FRACTION: f64 = 0.25;

/// The excitation of `input` sampled every `dt_s`, its power share in
/// `[omega_min_rad_s, omega_max_rad_s]` from Hann-windowed spectra of windows of
/// `min(T/2, 4·2π/ω_min)`.
///
/// # Errors
/// [`SysidError::Invalid`] for fewer than 8 samples or a bad step or band.
pub fn excitation(
    input: &[f64],
    dt_s: f64,
    omega_min_rad_s: f64,
    omega_max_rad_s: f64,
) -> Result<Excitation, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    crate::error::positive("omega_min_rad_s", omega_min_rad_s)?;
    if input.len() < 8 {
        return Err(SysidError::invalid(
            "input",
            format!("{} samples, at least 8 needed", input.len()),
        ));
    }
    if omega_max_rad_s <= omega_min_rad_s {
        return Err(SysidError::invalid(
            "omega_max_rad_s",
            format!("must exceed omega_min_rad_s = {omega_min_rad_s}, found {omega_max_rad_s}"),
        ));
    }
    let d = detrended(input);
    let rms = (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt();
    let dd: Vec<f64> = input.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect();
    let noise = (dd.iter().map(|v| v * v).sum::<f64>() / dd.len() as f64 / 6.0).sqrt();
    // A floor of 1e-12 of the input's size keeps a constant (rounding residue only) at SNR ≈ 0.
    let scale = input.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let snr = rms / noise.max(1e-12 * scale + f64::MIN_POSITIVE);
    let record_s = input.len() as f64 * dt_s;
    let window_s =
        (record_s / 2.0).min(PERIODS_PER_RECORD * std::f64::consts::TAU / omega_min_rad_s);
    let spectra = window_spectra(
        &[Segment {
            input: &d,
            output: &d,
        }],
        dt_s,
        window_s.max(4.0 * dt_s),
        0.5,
    )?;
    let (mut inside, mut total) = (0.0, 0.0);
    for (w, g) in spectra.omega_rad_s.iter().zip(&spectra.gxx).skip(1) {
        total += g;
        if (omega_min_rad_s..=omega_max_rad_s).contains(w) {
            inside += g;
        }
    }
    let band_fraction = if total > 0.0 { inside / total } else { 0.0 };
    Ok(Excitation {
        rms,
        noise,
        snr,
        band_fraction,
    })
}

/// `u` minus its least-squares line.
fn detrended(u: &[f64]) -> Vec<f64> {
    let n = u.len() as f64;
    let tm = (n - 1.0) / 2.0;
    let um = u.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in u.iter().enumerate() {
        let dt = i as f64 - tm;
        sxy += dt * (v - um);
        sxx += dt * dt;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    u.iter()
        .enumerate()
        .map(|(i, v)| v - um - slope * (i as f64 - tm))
        .collect()
}

/// Step 4 as a decision: `Err` naming `input_name` with the numbers when
/// `snr < MIN_SNR` or `band_fraction < MIN_BAND_FRACTION`.
///
/// # Errors
/// [`SysidError::Invalid`] with field `log`.
pub fn check_excitation(
    input_name: &str,
    e: &Excitation,
    band: (f64, f64),
) -> Result<(), SysidError> {
    if e.snr < MIN_SNR {
        return Err(SysidError::invalid(
            "log",
            format!(
                "insufficient excitation: {input_name} has a detrended RMS of {:.3e}, {:.2} times its noise level {:.3e} (at least {MIN_SNR} needed): fly a sweep or doublets on this axis",
                e.rms, e.snr, e.noise
            ),
        ));
    }
    if e.band_fraction < MIN_BAND_FRACTION {
        return Err(SysidError::invalid(
            "log",
            format!(
                "insufficient excitation: {:.0} % of the power of {input_name} lies within {:.3}–{:.3} rad/s (at least {:.0} % needed)",
                100.0 * e.band_fraction,
                band.0,
                band.1,
                100.0 * MIN_BAND_FRACTION
            ),
        ));
    }
    Ok(())
}

/// Step 5: the usable band of `est` ([`FrfEstimate::usable_band_rad_s`]) when it spans at
/// least an octave (`ω_hi ≥ 2 ω_lo`).
///
/// # Errors
/// [`SysidError::Invalid`] with field `log` naming the band found (or none).
pub fn coherent_octave(est: &FrfEstimate) -> Result<(f64, f64), SysidError> {
    match est.usable_band_rad_s {
        Some((lo, hi)) if hi >= 2.0 * lo => Ok((lo, hi)),
        Some((lo, hi)) => Err(SysidError::invalid(
            "log",
            format!(
                "no coherent octave: the usable band is {lo:.3}–{hi:.3} rad/s ({:.2} octaves, γ² ≥ 0.6)",
                (hi / lo).log2()
            ),
        )),
        None => Err(SysidError::invalid(
            "log",
            "no coherent octave: no frequency reaches γ² ≥ 0.6",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span(a: f64, b: f64) -> Interval {
        Interval {
            start_s: a,
            end_s: b,
        }
    }

    #[test]
    fn armed_and_airborne_intervals_intersect() {
        // Armed 20–26 s (state 2 from 20 s, 1 from 26 s), airborne 22–24 s.
        let arming = StateSeries {
            name: "vehicle_status.arming_state",
            t_s: &[0.0, 20.0, 26.0],
            value: &[1.0, 2.0, 1.0],
        };
        let landed = StateSeries {
            name: "vehicle_land_detected.landed",
            t_s: &[0.0, 22.0, 24.0],
            value: &[1.0, 0.0, 1.0],
        };
        let s = flight_segment(Some(&arming), Some(&landed), span(0.0, 30.0), None).unwrap();
        assert_eq!(s.interval, span(22.0, 24.0));
        assert!(s.airborne_known);
        assert_eq!(s.armed, vec![span(20.0, 26.0)]);
        // 2 s hold 4 periods of 4π rad/s (12.57) only: 1 rad/s needs 25.1 s.
        let e =
            flight_segment(Some(&arming), Some(&landed), span(0.0, 30.0), Some(1.0)).unwrap_err();
        assert!(
            e.to_string()
                .contains("too short for the lowest frequency 1 rad/s, which needs 25.1 s"),
            "{e}"
        );
        // Without a land detector the armed interval is used; it runs to the span's end.
        let open = StateSeries {
            value: &[1.0, 2.0, 2.0],
            ..arming
        };
        let s = flight_segment(Some(&open), None, span(0.0, 30.0), None).unwrap();
        assert_eq!(s.interval, span(20.0, 30.0));
        assert!(!s.airborne_known);
    }

    #[test]
    fn a_coherent_octave_is_required() {
        use crate::freq::{FrfOptions, estimate_frf};
        use crate::testutil::SplitMix;
        // White input over 120 s at 100 Hz; an output equal to the input is coherent over the
        // whole 0.5–20 rad/s (γ² = 1), an independent output nowhere (γ²_debiased < 0.6).
        let mut r = SplitMix(5);
        let u: Vec<f64> = (0..12_000).map(|_| r.gaussian()).collect();
        let v: Vec<f64> = (0..12_000).map(|_| r.gaussian()).collect();
        let opts = FrfOptions {
            omega_min_rad_s: 0.5,
            omega_max_rad_s: 20.0,
            n_points: 30,
            ..FrfOptions::for_record(120.0).unwrap()
        };
        let same = estimate_frf(
            &[Segment {
                input: &u,
                output: &u,
            }],
            0.01,
            &opts,
        )
        .unwrap();
        let (lo, hi) = coherent_octave(&same).unwrap();
        assert!(
            (lo - 0.5).abs() < 1e-9 && (hi - 20.0).abs() < 1e-9,
            "{lo} {hi}"
        );
        let none = estimate_frf(
            &[Segment {
                input: &u,
                output: &v,
            }],
            0.01,
            &opts,
        )
        .unwrap();
        let e = coherent_octave(&none).unwrap_err().to_string();
        assert!(e.starts_with("log: no coherent octave"), "{e}");
    }

    #[test]
    fn lowest_frequency_leaves_an_octave() {
        // 4·2π/10 s = 2.513 rad/s; an octave up is 5.03 rad/s.
        let w = lowest_frequency("segment", 10.0, 20.0).unwrap();
        assert!((w - 0.8 * std::f64::consts::PI).abs() < 1e-12);
        let e = lowest_frequency("segment", 10.0, 5.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("too short for the lowest frequency"), "{e}");
    }

    #[test]
    fn never_armed_names_the_values_and_span() {
        let arming = StateSeries {
            name: "vehicle_status.arming_state",
            t_s: &[0.0, 1.0],
            value: &[1.0, 1.0],
        };
        let e = flight_segment(Some(&arming), None, span(0.5, 69.493), None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log: never armed (vehicle_status.arming_state is 1 throughout 69.0 s): no flight to identify"
        );
        assert!(flight_segment(None, None, span(0.0, 1.0), None).is_err());
    }

    #[test]
    fn excitation_tells_a_sweep_from_noise() {
        // A 1 rad/s sine over 60 s at 100 Hz: RMS 1/√2 (to 1 %), second differences
        // (ω dt)² smaller, so the SNR is huge and all power is inside 0.5–2 rad/s.
        let u: Vec<f64> = (0..6000).map(|k| (k as f64 * 0.01).sin()).collect();
        let e = excitation(&u, 0.01, 0.5, 2.0).unwrap();
        assert!((e.rms - 0.5f64.sqrt()).abs() < 0.01, "{e:?}");
        assert!(e.snr > 1e3, "{e:?}");
        assert!(e.band_fraction > 0.9, "{e:?}");
        assert!(check_excitation("u", &e, (0.5, 2.0)).is_ok());
        // Alternating ±1 (white-like, all at Nyquist): σ_n = 4/√6 = 1.63, SNR 0.61.
        let n: Vec<f64> = (0..6000)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let e = excitation(&n, 0.01, 0.5, 2.0).unwrap();
        assert!((e.snr - 6f64.sqrt() / 4.0).abs() < 0.01, "{e:?}");
        let m = check_excitation("u", &e, (0.5, 2.0))
            .unwrap_err()
            .to_string();
        assert!(m.starts_with("log: insufficient excitation: u has"), "{m}");
        // A constant has no excitation at all.
        let e = excitation(&[0.3; 100], 0.01, 0.5, 2.0).unwrap();
        assert!(e.snr < 0.1, "{e:?}");
    }
}
