//! `voxen settings`: print the default render settings or a quality preset as TOML (the format
//! of `--settings FILE` and of `assets/presets/*.toml`), or check a settings file.
#![deny(unsafe_code)]
use crate::settings::{file, Quality};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
#[command(group = clap::ArgGroup::new("action").required(true).args(["print", "check"]))]
pub struct SettingsArgs {
    /// Print the settings (the defaults, or the `--quality` preset) to stdout.
    #[arg(long)]
    pub print: bool,
    /// With --print: the quality preset (low, medium, high, ultra).
    #[arg(long, value_parser = super::post_args::parse_quality, requires = "print")]
    pub quality: Option<Quality>,
    /// Check a settings file: exit 0 when it loads, 2 with the key and the reason when not.
    #[arg(long, value_name = "FILE")]
    pub check: Option<PathBuf>,
}

pub fn run(args: &SettingsArgs) -> anyhow::Result<()> {
    if let Some(p) = &args.check {
        file::load(p)?;
        println!("{}: ok", p.display());
    }
    if args.print {
        print!("{}", file::print_preset(args.quality));
    }
    Ok(())
}
