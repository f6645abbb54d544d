//! A generator of random valid programs, for property tests.

use std::fmt::Write as _;

/// A small deterministic pseudo-random source (xorshift64*).
pub struct Rng(u64);

impl Rng {
    /// A source seeded with `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n`.
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }

    /// True with probability `p` percent.
    pub fn chance(&mut self, p: u64) -> bool {
        self.below(100) < p
    }

    /// A decimal in `[lo, hi)` with up to 10 fraction digits.
    pub fn decimal(&mut self, lo: f64, hi: f64) -> String {
        let digits = [0usize, 1, 2, 3, 10][self.below(5) as usize];
        let v = lo + (hi - lo) * (self.below(1_000_000) as f64 / 1e6);
        format!("{v:.digits$}")
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len() as u64) as usize]
    }
}

const PARAMS: [&str; 5] = ["jaw", "brow", "sin", "left", "eyelid"];

/// Program generation state.
struct Gen {
    rng: Rng,
    macros: Vec<String>,
    text: String,
}

impl Gen {
    fn modifiers(&mut self, in_sequence: bool, allow_right: bool) -> Vec<String> {
        let mut out = Vec::new();
        if self.rng.chance(30) {
            out.push(if self.rng.chance(20) {
                "left".into()
            } else {
                format!("left={}", self.rng.decimal(-2.0, 3.0))
            });
        } else if !in_sequence && allow_right && self.rng.chance(15) {
            out.push(if self.rng.chance(30) {
                "right".into()
            } else {
                format!("right={}", self.rng.decimal(-2.0, 2.0))
            });
        }
        if self.rng.chance(25) {
            out.push(self.rng.pick(&["linear", "sin", "log", "exp"]).into());
        }
        if self.rng.chance(25) {
            out.push(self.rng.pick(&["add", "average", "overwrite"]).into());
        }
        out
    }

    fn atomic(&mut self, in_sequence: bool, in_parallel: bool, indent: usize) -> bool {
        let name = self.rng.pick(&PARAMS);
        let pad = "  ".repeat(indent);
        let mut params = self.modifiers(in_sequence, true);
        let mut elastic = false;
        match self.rng.below(3) {
            0 => {
                for p in ["in", "hold", "out"] {
                    if self.rng.chance(70) {
                        params.push(format!("{p}={}", self.rng.decimal(0.0, 3.0)));
                    }
                }
                params.push(format!("value={}", self.rng.decimal(-1.0, 1.0)));
                if self.rng.chance(30) {
                    params.push("connect".into());
                }
            }
            1 => {
                let min = self.rng.below(50) as f64 / 100.0;
                params.push(format!("min={min}"));
                params.push(format!("max={}", min + self.rng.below(50) as f64 / 100.0));
                if self.rng.chance(50) {
                    params.push(format!("freq={}", 0.1 + self.rng.below(300) as f64 / 100.0));
                } else {
                    params.push(format!(
                        "period={}",
                        0.2 + self.rng.below(400) as f64 / 100.0
                    ));
                }
                let right = params.iter().any(|p| p.starts_with("right"));
                let left_big = params.iter().any(|p| p.starts_with("left"));
                if in_parallel && !right && !left_big && self.rng.chance(40) {
                    elastic = true;
                } else {
                    params.push(format!("duration={}", self.rng.decimal(0.0, 4.0)));
                }
            }
            _ => {
                let n = 2 + self.rng.below(4);
                let mut t = 0.0;
                let mut times = Vec::new();
                let mut values = Vec::new();
                for _ in 0..n {
                    if !self.rng.chance(20) {
                        t += self.rng.below(200) as f64 / 100.0;
                    }
                    times.push(format!("{t}"));
                    values.push(self.rng.decimal(-1.0, 1.0));
                }
                let list = if params.is_empty() {
                    String::new()
                } else {
                    format!(" <{}>", params.join(","))
                };
                let _ = writeln!(
                    self.text,
                    "{pad}{name}{list} ( {}; {}; )",
                    times.join(" "),
                    values.join(" ")
                );
                return false;
            }
        }
        self.rng_shuffle(&mut params);
        let _ = writeln!(self.text, "{pad}{name} <{}>;", params.join(","));
        elastic
    }

    fn rng_shuffle(&mut self, items: &mut [String]) {
        for i in (1..items.len()).rev() {
            let j = self.rng.below(i as u64 + 1) as usize;
            items.swap(i, j);
        }
    }

    /// Writes a group; returns nothing. At least one child is not elastic.
    fn group(&mut self, depth: usize, indent: usize) {
        let sequence = self.rng.chance(50);
        let pad = "  ".repeat(indent);
        self.text += if sequence { "{\n" } else { "[\n" };
        let n = 1 + self.rng.below(4);
        let mut fixed = false;
        let mut elastic_seen = false;
        for i in 0..n {
            let last = i == n - 1;
            match self.rng.below(10) {
                0..=5 => {
                    let elastic = self.atomic(sequence, !sequence, indent + 1);
                    fixed |= !elastic;
                    elastic_seen |= elastic;
                }
                6 | 7 if depth < 3 => {
                    let mods = self.modifiers(sequence, true);
                    let list = if mods.is_empty() {
                        String::new()
                    } else {
                        format!("<{}> ", mods.join(","))
                    };
                    let _ = write!(self.text, "{pad}  {list}");
                    self.group(depth + 1, indent + 1);
                    fixed = true;
                }
                _ if !self.macros.is_empty() => {
                    let m = self.macros[self.rng.below(self.macros.len() as u64) as usize].clone();
                    let mods = self.modifiers(sequence, true);
                    let list = if mods.is_empty() {
                        String::new()
                    } else {
                        format!(" <{}>", mods.join(","))
                    };
                    let _ = writeln!(self.text, "{pad}  {m}{list};");
                    fixed = true;
                }
                _ => {
                    let elastic = self.atomic(sequence, !sequence, indent + 1);
                    fixed |= !elastic;
                    elastic_seen |= elastic;
                }
            }
            // Elastic children start before 3 s; a fixed child of 5 s keeps
            // every one of them inside the parallel.
            if last && (!fixed || (elastic_seen && !sequence)) {
                let _ = writeln!(self.text, "{pad}  jaw <hold=5,value=0.5>;");
            }
        }
        let _ = writeln!(self.text, "{pad}{}", if sequence { "}" } else { "]" });
    }
}

/// A random valid program (no profile, no expression files).
pub fn random_program(seed: u64) -> String {
    let mut g = Gen {
        rng: Rng::new(seed),
        macros: Vec::new(),
        text: String::new(),
    };
    for i in 0..g.rng.below(3) {
        let name = format!("m{i}");
        let _ = write!(g.text, "def {name} ");
        g.group(2, 0);
        g.macros.push(name);
    }
    g.text += "main ";
    if g.rng.chance(20) {
        let _ = write!(g.text, "<left={}> ", g.rng.decimal(-0.5, 2.0));
    }
    // The first fixed fade keeps the program longer than 0 s: main's
    // `left` is above -1 s (-0.5 written with no fraction digit is -0).
    g.text += "{\n  jaw <hold=1,value=0.1>;\n  ";
    g.group(0, 1);
    g.text += "}\n";
    g.text
}
