//! The shapes of [`Shape::apply`] as types, so that a loop over a run of
//! instants is compiled once per shape with the shape's formula inline.
//! Each does exactly the operations of `Shape::apply` (a unit test holds
//! them to it, to the bit).

use mimic_analysis::Shape;

/// One shape's `f(u)`.
pub(crate) trait ShapeFn {
    /// The shape.
    const SHAPE: Shape;
    /// `f(u)` for `u` in `[0, 1]`, as [`Shape::apply`] computes it.
    fn apply(u: f64) -> f64;
}

/// `u`.
pub(crate) struct Linear;
/// `(1 − cos πu) / 2`.
pub(crate) struct Sin;
/// `log10(1 + 9u)`.
pub(crate) struct Log;
/// `(10^u − 1) / 9`.
pub(crate) struct Exp;

impl ShapeFn for Linear {
    const SHAPE: Shape = Shape::Linear;

    #[inline(always)]
    fn apply(u: f64) -> f64 {
        u
    }
}

impl ShapeFn for Sin {
    const SHAPE: Shape = Shape::Sin;

    #[inline(always)]
    fn apply(u: f64) -> f64 {
        (1.0 - (std::f64::consts::PI * u).cos()) / 2.0
    }
}

impl ShapeFn for Log {
    const SHAPE: Shape = Shape::Log;

    #[inline(always)]
    fn apply(u: f64) -> f64 {
        (1.0 + 9.0 * u).log10()
    }
}

impl ShapeFn for Exp {
    const SHAPE: Shape = Shape::Exp;

    #[inline(always)]
    fn apply(u: f64) -> f64 {
        (10f64.powf(u) - 1.0) / 9.0
    }
}

/// Something to do with each shape's type: [`with_shape`] calls `run`
/// with the type of the shape it is given.
pub(crate) trait ForShape {
    /// What the work gives back.
    type Output;
    /// The work, for shape `S`.
    fn run<S: ShapeFn>(self) -> Self::Output;
}

/// `work.run::<S>()` for the type `S` of `shape`.
#[inline]
pub(crate) fn with_shape<W: ForShape>(shape: Shape, work: W) -> W::Output {
    match shape {
        Shape::Linear => work.run::<Linear>(),
        Shape::Sin => work.run::<Sin>(),
        Shape::Log => work.run::<Log>(),
        Shape::Exp => work.run::<Exp>(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Apply(f64);

    impl ForShape for Apply {
        type Output = f64;
        fn run<S: ShapeFn>(self) -> f64 {
            S::apply(self.0)
        }
    }

    #[test]
    fn the_shape_types_compute_shape_apply_to_the_bit() {
        let shapes = [Shape::Linear, Shape::Sin, Shape::Log, Shape::Exp];
        for k in 0..=100_000 {
            let u = k as f64 / 100_000.0;
            for u in [u, u * (1.0 - f64::EPSILON), 1.0 / (k as f64 + 1.0)] {
                for shape in shapes {
                    assert_eq!(
                        with_shape(shape, Apply(u)).to_bits(),
                        shape.apply(u).to_bits(),
                        "{shape:?} {u}"
                    );
                }
            }
        }
    }
}
