//! Benchmarks (placeholder).
fn main() {
    divan::main();
}
