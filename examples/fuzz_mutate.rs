//! A dependency-free mutation fuzzer for the loaders, for machines without cargo-fuzz (it is
//! not coverage-guided: random byte flips, inserts, deletions, splices and truncations of the
//! seeds, a few mutations deep). A panic is a finding: the input is written to
//! `fuzz/regressions/<target>/crash-<hash>` before the process aborts, for
//! `tests/fuzz_regressions.rs` to replay. `scripts/fuzz.sh` runs it when cargo-fuzz is absent.
//!
//! cargo run --release --example fuzz_mutate -- TARGET SECONDS SEED_FILE...
use std::path::PathBuf;
use std::time::{Duration, Instant};
use voxen::scene::load::fuzz::Target;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
}

const INTERESTING: &[u32] = &[0, 1, 2, 3, 4, 7, 8, 15, 16, 255, 256, 1024, 65535, 65536, 0x7fff_ffff, 0x8000_0000, 0xffff_ffff];

fn mutate(rng: &mut Rng, seeds: &[Vec<u8>], b: &mut Vec<u8>) {
    for _ in 0..1 + rng.below(4) {
        let len = b.len();
        match rng.below(8) {
            0 if len > 0 => b[rng.below(len)] ^= 1 << rng.below(8),
            1 if len > 0 => b[rng.below(len)] = rng.next() as u8,
            2 if len >= 4 => {
                let i = rng.below(len - 3);
                let v = INTERESTING[rng.below(INTERESTING.len())].to_le_bytes();
                b[i..i + 4].copy_from_slice(&v);
            }
            3 if len > 0 => {
                let i = rng.below(len);
                let n = 1 + rng.below((len - i).min(64));
                b.drain(i..i + n);
            }
            4 => {
                let i = rng.below(len + 1);
                let n = 1 + rng.below(16);
                let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                b.splice(i..i, bytes);
            }
            5 if len > 0 => b.truncate(rng.below(len)),
            6 => {
                // splice a piece of another seed
                let o = &seeds[rng.below(seeds.len())];
                if !o.is_empty() {
                    let s = rng.below(o.len());
                    let n = 1 + rng.below((o.len() - s).min(256));
                    let i = rng.below(len + 1);
                    b.splice(i..i, o[s..s + n].iter().copied());
                }
            }
            _ if len > 0 => {
                // ASCII digits: grow a number in a text format
                let i = rng.below(len);
                if b[i].is_ascii_digit() {
                    b.splice(i..i, std::iter::repeat_n(b'9', 1 + rng.below(12)));
                }
            }
            _ => b.push(rng.next() as u8),
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(target), Some(secs)) = (args.get(1).and_then(|n| Target::from_name(n)), args.get(2).and_then(|s| s.parse::<u64>().ok())) else {
        eprintln!("usage: fuzz_mutate TARGET SECONDS SEED_FILE...  (targets: {})", Target::ALL.map(|t| t.name()).join(" "));
        std::process::exit(2);
    };
    let mut seeds: Vec<Vec<u8>> = args[3..].iter().filter_map(|p| std::fs::read(p).ok()).filter(|s| s.len() <= 4 << 20).collect();
    if seeds.is_empty() {
        seeds.push(Vec::new());
    }
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions").join(target.name());
    let current: std::sync::Arc<std::sync::Mutex<Vec<u8>>> = Default::default();
    let hook_input = current.clone();
    let hook_out = out.clone();
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if let Ok(b) = hook_input.lock() {
            let h = b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| (h ^ x as u64).wrapping_mul(0x100_0000_01b3));
            let _ = std::fs::create_dir_all(&hook_out);
            let f = hook_out.join(format!("crash-{h:016x}"));
            let _ = std::fs::write(&f, &*b);
            eprintln!("fuzz_mutate: finding written to {}", f.display());
        }
        default_hook(info);
        std::process::abort();
    }));
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ std::process::id() as u64);
    let start = Instant::now();
    let mut execs = 0u64;
    for s in &seeds {
        if let Ok(mut c) = current.lock() {
            c.clone_from(s);
        }
        target.run(s);
        execs += 1;
    }
    while start.elapsed() < Duration::from_secs(secs) {
        let mut b = seeds[rng.below(seeds.len())].clone();
        mutate(&mut rng, &seeds, &mut b);
        if let Ok(mut c) = current.lock() {
            c.clone_from(&b);
        }
        target.run(&b);
        execs += 1;
    }
    let s = start.elapsed().as_secs_f64();
    println!("{}: {execs} executions in {s:.0} s ({:.0}/s), {} seeds, no finding", target.name(), execs as f64 / s, seeds.len());
}
