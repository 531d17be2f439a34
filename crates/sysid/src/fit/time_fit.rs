//! Transfer function with delay fitted in the time domain to a recorded response, such as
//! the step responses of seed `000_0c5d9b5842edcee3.txt` §VI (the AR.Drone's responses to
//! steps in pitch, roll, yaw rate and vertical velocity, fitted to transfer functions
//! whose order follows the model's analysis, and judged by their transient, overshoot and
//! steady state).
//!
//! Minimises the output error `Σ_k (ŷ_k − y_k)²`, `ŷ` the response of
//! `(b_0 s^m + … + b_m)/(s^n + a_1 s^{n−1} + … + a_n) e^{−τs}` to the recorded input from
//! rest ([`crate::simulate_tf`]), by Levenberg–Marquardt with `0 ≤ τ ≤ τ_max`. Starts: all
//! poles at `−p` for `p` log-spaced from `5/T_rec` to `0.2/Δt`, the static gain by least
//! squares, and `τ₀` the lag between the first times input and output pass 5 % of their
//! largest excursion. The start with the lowest error wins. The score reported is the
//! variance accounted for, `VAF = 1 − var(y − ŷ)/var(y)`.

use rotorlab_lti::{Domain, TransferFunction};

use super::lm::{LmOptions, levenberg_marquardt};
use crate::freq::Segment;
use crate::{SysidError, simulate_tf, variance_accounted_for};

/// Structure and search options of [`fit_tf_time`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeFitOptions {
    /// Numerator degree `m`.
    pub num_degree: usize,
    /// Denominator degree `n` (≥ 1, ≥ m).
    pub den_degree: usize,
    /// Largest delay \[s\].
    pub tau_max_s: f64,
    /// Number of starting pole positions (≥ 1).
    pub starts: usize,
    /// Levenberg–Marquardt options.
    pub lm: LmOptions,
}

impl Default for TimeFitOptions {
    /// Second-order low-pass with up to 0.5 s of delay, 5 starts, 100 iterations each.
    fn default() -> Self {
        Self {
            num_degree: 0,
            den_degree: 2,
            tau_max_s: 0.5,
            starts: 5,
            lm: LmOptions {
                max_iter: 100,
                ..LmOptions::default()
            },
        }
    }
}

/// A time-domain fit.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeFit {
    /// The model, continuous, with its delay.
    pub tf: TransferFunction,
    /// Root-mean-square output error (unit of `y`).
    pub rms_error: f64,
    /// Variance accounted for (1 is perfect).
    pub vaf: f64,
    /// `(starting pole [rad/s], Σ error²)` of every start.
    pub starts: Vec<(f64, f64)>,
}

fn onset(x: &[f64], dt_s: f64) -> f64 {
    let x0 = x.first().copied().unwrap_or(0.0);
    let peak = x.iter().fold(0.0_f64, |m, v| m.max((v - x0).abs()));
    x.iter()
        .position(|v| (v - x0).abs() > 0.05 * peak)
        .unwrap_or(0) as f64
        * dt_s
}

fn tf_of(p: &[f64], m: usize, n: usize) -> Result<TransferFunction, SysidError> {
    let mut den = vec![1.0];
    den.extend_from_slice(&p[m + 1..m + 1 + n]);
    Ok(
        TransferFunction::new(p[..=m].to_vec(), den, Domain::Continuous)?
            .with_delay(p[m + 1 + n].max(0.0))?,
    )
}

/// Fit a transfer function with delay to the response `y` of the input `u`, both sampled
/// every `dt_s` from rest (module documentation).
///
/// # Errors
/// As [`fit_tf_time_records`].
pub fn fit_tf_time(
    u: &[f64],
    y: &[f64],
    dt_s: f64,
    opts: &TimeFitOptions,
) -> Result<TimeFit, SysidError> {
    fit_tf_time_records(
        &[Segment {
            input: u,
            output: y,
        }],
        dt_s,
        opts,
    )
}

/// Fit one transfer function with delay to several records of the same manoeuvre, each
/// simulated from rest and all residuals minimised together (seed
/// `000_0c5d9b5842edcee3.txt` §VI: identical manoeuvres flown several times and combined).
/// The starting delay is taken from the first record; VAF and RMS error are over all.
///
/// # Errors
/// [`SysidError::Invalid`] for no record, a record whose input and output differ in length
/// or is too short, a bad structure or `τ_max`; [`SysidError::Fit`] when no start simulates
/// to a finite response.
pub fn fit_tf_time_records(
    records: &[Segment<'_>],
    dt_s: f64,
    opts: &TimeFitOptions,
) -> Result<TimeFit, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    let (m, n) = (opts.num_degree, opts.den_degree);
    if n == 0 || m > n {
        return Err(SysidError::invalid(
            "den_degree",
            format!("needs 1 ≤ den_degree and num_degree ≤ den_degree, found {m} and {n}"),
        ));
    }
    if !(opts.tau_max_s.is_finite() && opts.tau_max_s >= 0.0) {
        return Err(SysidError::invalid(
            "tau_max_s",
            format!("must be finite and ≥ 0, found {}", opts.tau_max_s),
        ));
    }
    let Some(first) = records.first() else {
        return Err(SysidError::invalid("records", "needs at least one record"));
    };
    let n_par = m + n + 2;
    for (i, r) in records.iter().enumerate() {
        if r.input.len() != r.output.len() || r.input.len() < 2 * n_par {
            return Err(SysidError::invalid(
                format!("record {i}"),
                format!(
                    "needs as many output as input samples and at least {}, found {} and {}",
                    2 * n_par,
                    r.output.len(),
                    r.input.len()
                ),
            ));
        }
    }
    let y_all: Vec<f64> = records
        .iter()
        .flat_map(|r| r.output.iter().copied())
        .collect();
    let t_rec = records.iter().map(|r| r.input.len()).max().unwrap_or(0) as f64 * dt_s;
    let tau0 = (onset(first.output, dt_s) - onset(first.input, dt_s)).clamp(0.0, opts.tau_max_s);
    let mut lower = vec![f64::NEG_INFINITY; n_par];
    let mut upper = vec![f64::INFINITY; n_par];
    lower[n_par - 1] = 0.0;
    upper[n_par - 1] = opts.tau_max_s;
    let simulate_all = |tf: &TransferFunction| -> Result<Vec<f64>, SysidError> {
        let mut out = Vec::with_capacity(y_all.len());
        for r in records {
            out.extend(simulate_tf(tf, dt_s, r.input)?);
        }
        Ok(out)
    };
    let residuals = |p: &[f64], r: &mut Vec<f64>| {
        r.clear();
        match tf_of(p, m, n).and_then(|tf| simulate_all(&tf)) {
            Ok(yh) => r.extend(yh.iter().zip(&y_all).map(|(a, b)| a - b)),
            Err(_) => r.extend(std::iter::repeat_n(f64::NAN, y_all.len())),
        }
    };
    let starts = opts.starts.max(1);
    let (p_lo, p_hi) = (5.0 / t_rec, 0.2 / dt_s);
    let mut tried = Vec::with_capacity(starts);
    let mut best: Option<(Vec<f64>, f64)> = None;
    for i in 0..starts {
        let pole = if starts == 1 {
            (p_lo * p_hi).sqrt()
        } else {
            p_lo * (p_hi / p_lo).powf(i as f64 / (starts - 1) as f64)
        };
        // (s + p)^n = Σ_k C(n, k) p^k s^{n−k}; the numerator gives unit DC gain, then the
        // least-squares static gain.
        let mut den = Vec::with_capacity(n + 1);
        let mut binom = 1.0;
        for k in 0..=n {
            den.push(binom * pole.powi(k as i32));
            binom = binom * (n - k) as f64 / (k + 1) as f64;
        }
        let mut p0 = vec![0.0; m + 1];
        p0[m] = den[n];
        p0.extend_from_slice(&den[1..]);
        p0.push(tau0);
        let mut r = Vec::new();
        residuals(&p0, &mut r);
        let (num, dd) = r
            .iter()
            .zip(&y_all)
            .map(|(e, yk)| (e + yk, yk))
            .fold((0.0, 0.0), |(a, b), (h, yk)| (a + h * yk, b + h * h));
        if dd > 0.0 && (num / dd).is_finite() {
            p0[m] *= num / dd;
        }
        let res = levenberg_marquardt(residuals, &p0, &lower, &upper, opts.lm);
        tried.push((pole, res.cost));
        if res.cost.is_finite() && best.as_ref().is_none_or(|b| res.cost < b.1) {
            best = Some((res.params, res.cost));
        }
    }
    let Some((p, cost)) = best else {
        return Err(SysidError::Fit {
            message: "no start simulated to a finite response".into(),
        });
    };
    let tf = tf_of(&p, m, n)?;
    let yh = simulate_all(&tf)?;
    Ok(TimeFit {
        tf,
        rms_error: (cost / y_all.len() as f64).sqrt(),
        vaf: variance_accounted_for(&y_all, &yh),
        starts: tried,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{Pulse, PulseShape};
    use crate::testutil::SplitMix;
    use rotorlab_lti::stepinfo::{StepInfoOptions, stepinfo};

    #[test]
    fn step_response_of_a_delayed_second_order_system() {
        // Seed 000 §VI: a 0.2 step at t = 1 s into 4/(s² + 1.6s + 4) e^{−0.1 s} (ω_n = 2 rad/s,
        // ζ = 0.4: 25.4 % overshoot), 8 s at 100 Hz, output noise σ = 0.002 (1 % of the step).
        // Tolerances: ω_n within 3 %, ζ within 5 %, DC gain within 2 %, τ within 10 ms, VAF >
        // 0.99, and the fitted step's overshoot within 2 %-points of the truth's (the seed's
        // criteria: transient, overshoot, steady state).
        let dt = 0.01;
        let u = Pulse::new(PulseShape::Step, 0.2, 1.0, 1.0)
            .unwrap()
            .generate(8.0, dt)
            .unwrap()
            .value;
        let truth = TransferFunction::new(vec![4.0], vec![1.0, 1.6, 4.0], Domain::Continuous)
            .unwrap()
            .with_delay(0.1)
            .unwrap();
        let clean = simulate_tf(&truth, dt, &u).unwrap();
        let mut rng = SplitMix(5);
        let y: Vec<f64> = clean.iter().map(|v| v + 0.002 * rng.gaussian()).collect();
        let fit = fit_tf_time(&u, &y, dt, &TimeFitOptions::default()).unwrap();
        let den = fit.tf.den();
        let wn = den[2].sqrt();
        assert!((wn / 2.0 - 1.0).abs() < 0.03, "ω_n = {wn}");
        assert!((den[1] / (2.0 * wn) / 0.4 - 1.0).abs() < 0.05, "{den:?}");
        assert!((fit.tf.num()[0] / den[2] - 1.0).abs() < 0.02);
        assert!(
            (fit.tf.delay_s() - 0.1).abs() < 0.01,
            "τ = {}",
            fit.tf.delay_s()
        );
        assert!(fit.vaf > 0.99, "VAF = {}", fit.vaf);
        let t: Vec<f64> = (0..700).map(|k| k as f64 * dt).collect();
        let info =
            |v: &[f64]| stepinfo(&t, &v[100..800], 0.0, 0.2, StepInfoOptions::default()).unwrap();
        let fitted = simulate_tf(&fit.tf, dt, &u).unwrap();
        let (a, b) = (info(&fitted), info(&clean));
        assert!(
            (a.overshoot_pct - b.overshoot_pct).abs() < 2.0,
            "{} vs {}",
            a.overshoot_pct,
            b.overshoot_pct
        );
        assert!(fit_tf_time(&u[..3], &y[..3], dt, &TimeFitOptions::default()).is_err());
    }

    #[test]
    fn two_repeated_steps_fit_together() {
        // Seed 000 §VI: the same step flown twice (0.2 and −0.15, different noise) and fitted
        // jointly: ω_n within 3 %, τ within 10 ms, VAF > 0.99 over both.
        let dt = 0.01;
        let truth = TransferFunction::new(vec![4.0], vec![1.0, 1.6, 4.0], Domain::Continuous)
            .unwrap()
            .with_delay(0.1)
            .unwrap();
        let mut rng = SplitMix(8);
        let mut make = |a: f64| {
            let u = Pulse::new(PulseShape::Step, a, 1.0, 0.5)
                .unwrap()
                .generate(6.0, dt)
                .unwrap()
                .value;
            let y: Vec<f64> = simulate_tf(&truth, dt, &u)
                .unwrap()
                .iter()
                .map(|v| v + 0.002 * rng.gaussian())
                .collect();
            (u, y)
        };
        let (u1, y1) = make(0.2);
        let (u2, y2) = make(-0.15);
        let recs = [
            Segment {
                input: &u1,
                output: &y1,
            },
            Segment {
                input: &u2,
                output: &y2,
            },
        ];
        let fit = fit_tf_time_records(&recs, dt, &TimeFitOptions::default()).unwrap();
        let wn = fit.tf.den()[2].sqrt();
        assert!((wn / 2.0 - 1.0).abs() < 0.03, "ω_n = {wn}");
        assert!(
            (fit.tf.delay_s() - 0.1).abs() < 0.01,
            "τ = {}",
            fit.tf.delay_s()
        );
        assert!(fit.vaf > 0.99, "VAF = {}", fit.vaf);
        let e = fit_tf_time_records(&[], dt, &TimeFitOptions::default()).unwrap_err();
        assert!(e.to_string().starts_with("records:"), "{e}");
    }
}
