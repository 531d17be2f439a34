//! Subspace identification of a discrete MIMO state-space model by N4SID (Van Overschee &
//! De Moor, *Subspace Identification for Linear Systems*, 1996, ch. 4, with the N4SID
//! weights `W₁ = I`, `W₂ = I`):
//!
//! 1. block Hankel matrices of `2i` block rows, past `W_p = [U_p; Y_p]`, future `U_f`, `Y_f`;
//! 2. oblique projection `O_i = Y_f /_{U_f} W_p` (the `W_p` part of the least-squares
//!    regression of `Y_f` on `[W_p; U_f]`);
//! 3. SVD `O_i = U S Vᵀ`; order `n` given or at the largest fall of `σ`;
//!    `Γ_i = U₁ S₁^{1/2}`;
//! 4. `C` = first block row of `Γ_i`, `A = Γ̲^† Γ̄` (shift invariance; stabilised by
//!    Maciejowski's `Γ_i^† [Γ̄; 0]` if it is not stable);
//! 5. `B`, `D`, `x₀` by linear least squares on the simulated output.

mod estimate;
mod subspace;

pub use estimate::{N4sidOptions, N4sidResult, n4sid};
