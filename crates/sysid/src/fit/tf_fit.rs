//! Transfer function with delay fitted to a measured frequency response:
//! `T_c(s) = (b_0 s^m + … + b_m)/(s^n + a_1 s^{n−1} + … + a_n) · e^{−τs}`, the form of seed
//! `001_4e85cbc9babbdfaf.txt` §3.2.1 (`θ/θ_cmd = (K_D s² + K_P s + K_I)/(s³ + …) e^{−τs}`),
//! minimising Tischler's `J` ([`super::cost`]) by Levenberg–Marquardt ([`super::lm`]) from
//! several starts: for each starting delay `τ₀ ∈ {0, ¼, ½, ¾, 1}·τ_max`, Levy/
//! Sanathanan–Koerner starting coefficients ([`super::levy`]) then all of `(b, a, τ)` free,
//! `0 ≤ τ ≤ τ_max`. The fit with the lowest `J` is returned.

use num_complex::Complex64 as Complex;
use rotorlab_lti::{Domain, TransferFunction};

use super::lm::{LmOptions, levenberg_marquardt};
use super::{FitData, J_GOOD, levy::levy_sk};
use crate::SysidError;
use crate::freq::FrfEstimate;

/// The model structure and search options of [`fit_tf`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TfFitOptions {
    /// Numerator degree `m`.
    pub num_degree: usize,
    /// Denominator degree `n` (≥ 1, ≥ m).
    pub den_degree: usize,
    /// Largest delay searched \[s\] (0: no delay fitted).
    pub tau_max_s: f64,
    /// Number of starting delays, spread evenly over `[0, τ_max]` (≥ 1).
    pub starts: usize,
    /// Levenberg–Marquardt options.
    pub lm: LmOptions,
}

impl Default for TfFitOptions {
    /// A second-order low-pass `b₀/(s² + a₁s + a₂)` with up to 0.2 s of delay, 5 starts.
    fn default() -> Self {
        Self {
            num_degree: 0,
            den_degree: 2,
            tau_max_s: 0.2,
            starts: 5,
            lm: LmOptions::default(),
        }
    }
}

/// A fitted transfer function with its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct TfFit {
    /// The model, continuous, with the fitted delay.
    pub tf: TransferFunction,
    /// Tischler's `J` of the model on the data.
    pub cost_j: f64,
    /// Number of frequencies `n_ω` the cost is over.
    pub n_omega: usize,
    /// `(τ₀ [s], J)` of every start.
    pub starts: Vec<(f64, f64)>,
    /// Iterations of the winning start.
    pub iterations: usize,
}

impl TfFit {
    /// `J ≤ 100`, an acceptable fit (Tischler & Remple ch. 11).
    #[must_use]
    pub fn is_good(&self) -> bool {
        self.cost_j <= J_GOOD
    }
}

impl FitData {
    /// The usable points of `est` with `omega_min_rad_s ≤ ω ≤ omega_max_rad_s`.
    ///
    /// # Errors
    /// [`SysidError::Fit`] when fewer than two points remain.
    pub fn from_estimate(
        est: &FrfEstimate,
        omega_min_rad_s: f64,
        omega_max_rad_s: f64,
    ) -> Result<Self, SysidError> {
        let mut d = Self {
            omega_rad_s: Vec::new(),
            h: Vec::new(),
            coherence: Vec::new(),
        };
        for k in 0..est.omega_rad_s.len() {
            let w = est.omega_rad_s[k];
            if est.usable[k] && (omega_min_rad_s..=omega_max_rad_s).contains(&w) {
                d.omega_rad_s.push(w);
                d.h.push(est.h[k]);
                d.coherence.push(est.coherence[k]);
            }
        }
        if d.len() < 2 {
            return Err(SysidError::Fit {
                message: format!(
                    "fewer than two usable frequencies within {omega_min_rad_s}–{omega_max_rad_s} rad/s"
                ),
            });
        }
        Ok(d)
    }
}

/// `T_c(jω)` of the parameter vector `p = [b_0 … b_m, a_1 … a_n, τ]` at every frequency.
fn model_values(p: &[f64], m: usize, n: usize, omega: &[f64], out: &mut Vec<Complex>) {
    out.clear();
    for &w in omega {
        let s = Complex::new(0.0, w);
        let num = p[..=m]
            .iter()
            .fold(Complex::new(0.0, 0.0), |acc, c| acc * s + c);
        let den = p[m + 1..m + 1 + n]
            .iter()
            .fold(Complex::new(1.0, 0.0), |acc, c| acc * s + c);
        out.push(num / den * Complex::from_polar(1.0, -w * p[m + 1 + n]));
    }
}

/// Fit a transfer function with delay to `data` (module documentation).
///
/// # Errors
/// [`SysidError::Invalid`] for a bad structure or `τ_max`; [`SysidError::Fit`] when no
/// start gives a finite model or there are fewer data points than parameters.
pub fn fit_tf(data: &FitData, opts: &TfFitOptions) -> Result<TfFit, SysidError> {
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
    let n_par = m + 1 + n + 1;
    if 2 * data.len() < n_par {
        return Err(SysidError::Fit {
            message: format!(
                "{} frequencies are too few for {n_par} parameters",
                data.len()
            ),
        });
    }
    let mut lower = vec![f64::NEG_INFINITY; n_par];
    let mut upper = vec![f64::INFINITY; n_par];
    lower[n_par - 1] = 0.0;
    upper[n_par - 1] = opts.tau_max_s;
    let starts = opts.starts.max(1);
    let mut tried = Vec::with_capacity(starts);
    let mut best: Option<(Vec<f64>, f64, usize)> = None;
    let mut values = Vec::with_capacity(data.len());
    for i in 0..starts {
        let tau0 = if starts == 1 {
            0.0
        } else {
            opts.tau_max_s * i as f64 / (starts - 1) as f64
        };
        let Some((num, den)) = levy_sk(data, m, n, tau0, 5) else {
            tried.push((tau0, f64::INFINITY));
            continue;
        };
        let mut p0: Vec<f64> = num;
        p0.extend_from_slice(&den[1..]);
        p0.push(tau0);
        let res = levenberg_marquardt(
            |p, r| {
                model_values(p, m, n, &data.omega_rad_s, &mut values);
                data.residuals_into(&values, r);
            },
            &p0,
            &lower,
            &upper,
            opts.lm,
        );
        tried.push((tau0, res.cost));
        if res.cost.is_finite() && best.as_ref().is_none_or(|b| res.cost < b.1) {
            best = Some((res.params, res.cost, res.iterations));
        }
    }
    let Some((p, cost_j, iterations)) = best else {
        return Err(SysidError::Fit {
            message: "no start gave a finite cost".into(),
        });
    };
    let mut den = vec![1.0];
    den.extend_from_slice(&p[m + 1..m + 1 + n]);
    let tf = TransferFunction::new(p[..=m].to_vec(), den, Domain::Continuous)?
        .with_delay(p[n_par - 1].max(0.0))?;
    Ok(TfFit {
        tf,
        cost_j,
        n_omega: data.len(),
        starts: tried,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::{FrfOptions, Segment, estimate_frf};
    use crate::signal::{SweepParams, TischlerSweep};
    use crate::simulate_tf;
    use crate::testutil::SplitMix;

    /// ω_n, ζ, DC gain of a second-order denominator `s² + a₁ s + a₂` over `b₀`.
    fn second_order(tf: &TransferFunction) -> (f64, f64, f64) {
        let (num, den) = (tf.num(), tf.den());
        let wn = den[2].sqrt();
        (wn, den[1] / (2.0 * wn), num[num.len() - 1] / den[2])
    }

    #[test]
    fn recovers_second_order_with_40_ms_delay_from_an_estimated_response() {
        // Truth: 36/(s² + 6s + 36) e^{−0.04 s} (ω_n = 6 rad/s, ζ = 0.5, DC gain 1), driven by
        // a 90 s Tischler sweep (seed 001 §3.3) with 20 dB SNR output noise; response
        // estimated by `estimate_frf`, fitted over its usable points 0.4–15 rad/s.
        // Tolerances: ω_n and DC gain within 2 %, ζ within 5 %, τ within 5 ms; J < 20
        // (well inside J ≤ 100, Tischler & Remple ch. 11).
        let dt = 0.01;
        let p = SweepParams {
            omega_min_rad_s: 0.2,
            omega_max_rad_s: 20.0,
            t_fade_s: 5.0,
            ..SweepParams::default()
        };
        let u = TischlerSweep::new(p).unwrap().generate(dt).unwrap().value;
        let truth = TransferFunction::new(vec![36.0], vec![1.0, 6.0, 36.0], Domain::Continuous)
            .unwrap()
            .with_delay(0.04)
            .unwrap();
        let mut y = simulate_tf(&truth, dt, &u).unwrap();
        let sigma = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64 / 100.0).sqrt();
        let mut rng = SplitMix(99);
        y.iter_mut().for_each(|v| *v += sigma * rng.gaussian());
        let o = FrfOptions {
            omega_min_rad_s: 0.4,
            omega_max_rad_s: 15.0,
            n_points: 40,
            ..FrfOptions::default()
        };
        let est = estimate_frf(
            &[Segment {
                input: &u,
                output: &y,
            }],
            dt,
            &o,
        )
        .unwrap();
        let data = FitData::from_estimate(&est, 0.4, 15.0).unwrap();
        let fit = fit_tf(&data, &TfFitOptions::default()).unwrap();
        let (wn, zeta, k) = second_order(&fit.tf);
        assert!((wn / 6.0 - 1.0).abs() < 0.02, "ω_n = {wn}");
        assert!((zeta / 0.5 - 1.0).abs() < 0.05, "ζ = {zeta}");
        assert!((k - 1.0).abs() < 0.02, "K = {k}");
        assert!(
            (fit.tf.delay_s() - 0.04).abs() < 0.005,
            "τ = {}",
            fit.tf.delay_s()
        );
        assert!(fit.cost_j < 20.0 && fit.is_good(), "J = {}", fit.cost_j);
        assert_eq!(fit.starts.len(), 5);
    }

    #[test]
    fn exact_third_order_acah_form() {
        // Seed 001 §3.2.1's attitude form (K_D s² + K_P s + K_I)/(s³ + (K_D − M_q)s² + K_P s + K_I)
        // e^{−τs} with K_D = 6.88, K_P = 10.931, K_I = 1.235 (Table 3.1, longitudinal),
        // M_q = −1 (assumed), τ = 0.175 s (Table 3.1), exact data on 0.3–20 rad/s: J < 0.01.
        let (kd, kp, ki, mq) = (6.88, 10.931, 1.235, -1.0);
        let truth = TransferFunction::new(
            vec![kd, kp, ki],
            vec![1.0, kd - mq, kp, ki],
            Domain::Continuous,
        )
        .unwrap()
        .with_delay(0.175)
        .unwrap();
        let w = crate::freq::log_grid(0.3, 20.0, 30).unwrap();
        let data = FitData {
            h: w.iter().map(|&x| truth.freq_eval(x)).collect(),
            coherence: vec![1.0; 30],
            omega_rad_s: w,
        };
        let o = TfFitOptions {
            num_degree: 2,
            den_degree: 3,
            tau_max_s: 0.3,
            ..TfFitOptions::default()
        };
        let fit = fit_tf(&data, &o).unwrap();
        // Over 0.3–20 rad/s a fast pole and a right-half-plane zero beyond the band act as
        // extra delay (the all-pass (1 − s/z)/(1 + s/p) ≈ e^{−(1/z + 1/p)s}), so τ trades
        // against them: this fit lands at τ ≈ 0.166 s with a pole near −201 rad/s and a zero
        // near +244 rad/s. What is identified is the response: within 0.1 dB and 1° of the
        // truth over the band, and τ within 15 ms.
        for &x in &data.omega_rad_s {
            let (a, b) = (fit.tf.freq_eval(x), truth.freq_eval(x));
            assert!(
                (20.0 * (a.norm() / b.norm()).log10()).abs() < 0.1,
                "ω = {x}"
            );
            assert!((a / b).arg().to_degrees().abs() < 1.0, "ω = {x}");
        }
        assert!(
            (fit.tf.delay_s() - 0.175).abs() < 0.015,
            "τ = {}",
            fit.tf.delay_s()
        );
        assert!(fit.cost_j < 0.01, "J = {}", fit.cost_j);
        assert!(
            fit_tf(
                &data,
                &TfFitOptions {
                    num_degree: 3,
                    den_degree: 2,
                    ..o
                }
            )
            .is_err()
        );
    }

    #[test]
    fn fourth_order_with_delay_from_an_estimated_response() {
        // Truth (the benchmark's): 9/(s² + 3.6s + 9) · 225/(s² + 12s + 225) e^{−0.04 s},
        // noise-free sweep 0.2–30 rad/s, estimate on 0.4–25 rad/s. The fitted b₀/(s⁴ + …)
        // e^{−τs} matches the truth within 1 dB and 5° over the fitted band, J < 10.
        let dt = 0.01;
        let mut den = vec![0.0; 5];
        for (i, x) in [1.0, 3.6, 9.0].iter().enumerate() {
            for (j, y) in [1.0, 12.0, 225.0].iter().enumerate() {
                den[i + j] += x * y;
            }
        }
        let truth = TransferFunction::new(vec![2025.0], den, Domain::Continuous)
            .unwrap()
            .with_delay(0.04)
            .unwrap();
        let p = SweepParams {
            omega_min_rad_s: 0.2,
            omega_max_rad_s: 30.0,
            t_fade_s: 5.0,
            ..SweepParams::default()
        };
        let u = TischlerSweep::new(p).unwrap().generate(dt).unwrap().value;
        let y = simulate_tf(&truth, dt, &u).unwrap();
        let o = FrfOptions {
            omega_min_rad_s: 0.4,
            omega_max_rad_s: 25.0,
            n_points: 60,
            ..FrfOptions::default()
        };
        let est = estimate_frf(
            &[Segment {
                input: &u,
                output: &y,
            }],
            dt,
            &o,
        )
        .unwrap();
        let data = FitData::from_estimate(&est, 0.4, 25.0).unwrap();
        let opts = TfFitOptions {
            num_degree: 0,
            den_degree: 4,
            ..TfFitOptions::default()
        };
        let fit = fit_tf(&data, &opts).unwrap();
        assert!(fit.cost_j < 10.0, "J = {}", fit.cost_j);
        for &x in &data.omega_rad_s {
            let (a, b) = (fit.tf.freq_eval(x), truth.freq_eval(x));
            assert!(
                (20.0 * (a.norm() / b.norm()).log10()).abs() < 1.0,
                "ω = {x}"
            );
            assert!((a / b).arg().to_degrees().abs() < 5.0, "ω = {x}");
        }
    }
}
