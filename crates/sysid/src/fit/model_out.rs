//! Identified transfer functions as `rotorlab-lti` model files (`lti::ModelFile`, written
//! by `lti::write_model_file`), so an identified model feeds `analyze`, `design` and the
//! identified-model vehicles like any other model file.

use rotorlab_lti::{Model, ModelFile};

use super::{TfFit, TimeFit};

fn file(
    tf: &rotorlab_lti::TransferFunction,
    name: &str,
    input: &str,
    output: &str,
    description: String,
    source: &str,
) -> ModelFile {
    let mut f = ModelFile::new(Model::Tf(tf.clone()));
    f.name = Some(name.to_string());
    f.description = Some(description);
    f.sources = vec![source.to_string()];
    f.input_labels = vec![input.to_string()];
    f.output_labels = vec![output.to_string()];
    f
}

impl TfFit {
    /// The fit as a model file named `name`, from `input` to `output` (labels), its
    /// description giving Tischler's `J` and `n_ω`, `source` naming the record.
    #[must_use]
    pub fn to_model_file(&self, name: &str, input: &str, output: &str, source: &str) -> ModelFile {
        let description = format!(
            "identified in the frequency domain: Tischler's J = {:.3} over {} frequencies",
            self.cost_j, self.n_omega
        );
        file(&self.tf, name, input, output, description, source)
    }
}

impl TimeFit {
    /// The fit as a model file named `name`, from `input` to `output` (labels), its
    /// description giving the variance accounted for, `source` naming the record.
    #[must_use]
    pub fn to_model_file(&self, name: &str, input: &str, output: &str, source: &str) -> ModelFile {
        let description = format!(
            "identified in the time domain: VAF = {:.4}, RMS error {:.4e}",
            self.vaf, self.rms_error
        );
        file(&self.tf, name, input, output, description, source)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorlab_lti::{Domain, TransferFunction, parse_model_file, write_model_file};

    #[test]
    fn model_file_round_trip() {
        // write → parse keeps the coefficients and the delay to the bit (the writer prints
        // shortest round-trip numbers) and the labels.
        let tf = TransferFunction::new(vec![36.2], vec![1.0, 6.1, 36.3], Domain::Continuous)
            .unwrap()
            .with_delay(0.0399)
            .unwrap();
        let fit = TfFit {
            tf: tf.clone(),
            cost_j: 0.19,
            n_omega: 40,
            starts: vec![(0.0, 0.19)],
            iterations: 12,
        };
        let f = fit.to_model_file("pitch", "delta_pitch", "theta_rad", "sweep.csv");
        let text = write_model_file(&f).unwrap();
        let back = parse_model_file(&text).unwrap();
        assert_eq!(back.model, Model::Tf(tf));
        assert_eq!(back.output_labels, vec!["theta_rad".to_string()]);
        assert!(back.description.unwrap().contains("J = 0.190 over 40"));
    }
}
