//! Generated programs of a given size, for benchmarks and load tests.

use std::fmt::Write as _;

/// A program of `actions` atomic actions over about `seconds` of animation
/// on `parameters` parameters: one sequence per parameter, side by side in
/// a parallel, cycling through fades (all shapes, some with `connect`),
/// oscillations and keyframes.
pub fn long_program(actions: usize, parameters: usize, seconds: f64) -> String {
    let parameters = parameters.max(1);
    let per_parameter = actions.div_ceil(parameters);
    let slot = seconds / per_parameter.max(1) as f64;
    let mut text = String::from("main [\n");
    for p in 0..parameters {
        let _ = writeln!(text, "  {{");
        for i in 0..per_parameter.min(actions.saturating_sub(p * per_parameter)) {
            let name = format!("param_{p:02}");
            let third = slot / 3.0;
            let _ = match (i + p) % 6 {
                0 => writeln!(
                    text,
                    "    {name} <in={third:.3},hold={third:.3},out={third:.3},value=0.6,sin>;"
                ),
                1 => writeln!(
                    text,
                    "    {name} <in={third:.3},hold={third:.3},out={third:.3},value=0.4,connect,exp>;"
                ),
                2 => writeln!(
                    text,
                    "    {name} <min=0.1,max=0.3,period=0.7,duration={slot:.3}>;"
                ),
                3 => writeln!(
                    text,
                    "    {name} ( 0 {:.3} {:.3} {slot:.3}; 0.1 0.5 0.2 0; )",
                    slot / 4.0,
                    slot / 2.0
                ),
                4 => writeln!(
                    text,
                    "    {name} <in={third:.3},out={third:.3},value=0.3,log,left={third:.3}>;"
                ),
                _ => writeln!(
                    text,
                    "    {name} <min=0,max=0.2,freq=1.5,duration={slot:.3},linear>;"
                ),
            };
        }
        let _ = writeln!(text, "  }}");
    }
    text.push_str("]\n");
    text
}

#[cfg(test)]
mod tests {
    #[test]
    fn generates_the_requested_size() {
        let text = super::long_program(100, 10, 60.0);
        assert_eq!(text.matches(';').count() - text.matches("( ").count(), 100);
    }
}
