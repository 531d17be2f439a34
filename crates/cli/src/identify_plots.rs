//! Figures of `rotorlab identify`: the measured frequency response with its coherence
//! (and a fitted model over it), and measured against fitted time responses, converted
//! into the report crate's plain structs.

use std::path::{Path, PathBuf};

use rotorlab_lti::{Complex, TransferFunction};
use rotorlab_report::{
    BodeCurve, BodeData, CoherenceCurve, PlotOptions, TimeResponseData, TimeSeries,
    plot_bode_with_coherence, plot_time_response,
};
use rotorlab_sysid::freq::FrfEstimate;

/// `T(jω) = N(jω)/D(jω) e^{−jωτ}` of a continuous transfer function with delay.
pub fn response(tf: &TransferFunction, w_rad_s: f64) -> Complex {
    tf.eval_rational(Complex::new(0.0, w_rad_s)) * Complex::from_polar(1.0, -w_rad_s * tf.delay_s())
}

/// Phase of `h` \[deg\] unwrapped to within 180° of `near`.
fn phase_near(h: Complex, near: f64) -> f64 {
    let p = h.arg().to_degrees();
    p + 360.0 * ((near - p) / 360.0).round()
}

/// Bode figure `<stem>.png|svg` of `est` (measured, with coherence, the usable limit 0.6
/// as a guide) and, when given, the fitted `tf` on the same frequencies, its phase put
/// on the branch of the measured phase.
pub fn bode(
    stem: &Path,
    title: &str,
    est: &FrfEstimate,
    tf: Option<&TransferFunction>,
) -> anyhow::Result<Vec<PathBuf>> {
    let w = est.omega_rad_s.clone();
    let mut curves = vec![BodeCurve {
        label: "measured".into(),
        w_rad_s: w.clone(),
        mag_db: est.mag_db.clone(),
        phase_deg: est.phase_deg.clone(),
        phase_margin: None,
        gain_margin: None,
    }];
    if let Some(tf) = tf {
        let h: Vec<Complex> = w.iter().map(|&x| response(tf, x)).collect();
        let mut last = 0.0;
        let phase = h
            .iter()
            .zip(&est.phase_deg)
            .map(|(h, m)| {
                let near = if m.is_finite() { *m } else { last };
                last = phase_near(*h, near);
                last
            })
            .collect();
        curves.push(BodeCurve {
            label: "fit".into(),
            w_rad_s: w.clone(),
            mag_db: h.iter().map(|h| 20.0 * h.norm().log10()).collect(),
            phase_deg: phase,
            phase_margin: None,
            gain_margin: None,
        });
    }
    let data = BodeData {
        title: title.to_string(),
        curves,
    };
    let coherence = [CoherenceCurve {
        label: "measured".into(),
        w_rad_s: w,
        coherence: est.coherence.clone(),
    }];
    let f = plot_bode_with_coherence(&data, &coherence, Some(0.6), stem, &PlotOptions::default())
        .map_err(|e| anyhow::anyhow!("{}: {e}", stem.display()))?;
    Ok(vec![f.png, f.svg])
}

/// Time-response figure `<stem>.png|svg`: the measured output and the fitted model's.
pub fn time_fit(
    stem: &Path,
    title: &str,
    t_s: &[f64],
    measured: &[f64],
    fitted: &[f64],
) -> anyhow::Result<Vec<PathBuf>> {
    let data = TimeResponseData {
        title: title.to_string(),
        y_label: "output".into(),
        series: vec![
            TimeSeries {
                label: "measured".into(),
                t_s: t_s.to_vec(),
                y: measured.to_vec(),
            },
            TimeSeries {
                label: "fit".into(),
                t_s: t_s.to_vec(),
                y: fitted.to_vec(),
            },
        ],
        reference: None,
    };
    let f = plot_time_response(&data, stem, &PlotOptions::default())
        .map_err(|e| anyhow::anyhow!("{}: {e}", stem.display()))?;
    Ok(vec![f.png, f.svg])
}
