//! `hexevo encode`: a design in words (the JSON of `decode --json`, or a small TOML design
//! file written by hand) to its 212 bits; the inverse of `decode`.

use std::io::Read;
use std::path::PathBuf;

use clap::Args;

use super::args::load_config;
use crate::error::{Error, Result};
use crate::experiment::design_file::encode_text;

/// The design file format, shown by `hexevo encode --help`.
pub const FORMAT_HELP: &str = "\
DESIGN FILE (TOML; or the JSON that `hexevo decode BITS --json` prints):

  # A front UV sensor that walks straight to the goal; otherwise turn right.
  default_gait = \"right-7\"     # the default rule's gait (rule 12): a name or 0..15

  [[sensors]]                  # one table per sensor that is on; unlisted sensors are off
  slot = 8                     # 0-3 tactile corners (front-left, front-right, back-right,
                               # back-left), 4-7 IR and 8-11 UV sides (front, right, back, left)
  kind = \"uv\"                  # optional check: tactile, ir or uv, as the slot holds
  angle_deg = 0                # where it points: whole degrees 0..359, clockwise from the
                               # robot's forward direction (0 forward, 90 right, 270 left)
  range = 434                  # IR/UV only: cm, a multiple of 14 from 0 to 434 (0 never
                               # detects); a tactile feeler is always 25 cm long
  gait = \"straight\"            # the gait of this sensor's rule: a name or 0..15
  # enabled = false            # optional (default true): keep the genes, switch it off

Defaults for a listed sensor: angle_deg 0, range 0, gait 0. Keys `sensors_on`,
`rules_used`, `chromosome` and `fitness` (printed by `decode --json`) are accepted and not
used: the sensors and default_gait say it all. `angle_code` (0..511, printed by `decode
--json`) keeps the raw angle gene, so that `hexevo decode BITS --json | hexevo encode -`
gives back BITS exactly. Range steps and gait names come from the experiment config
(--config). Anything else is a one-line error naming the field, and exit status 2.";

/// `hexevo encode`.
#[derive(Debug, Args)]
#[command(after_help = FORMAT_HELP)]
pub struct EncodeArgs {
    /// A design file (TOML, or the JSON of `decode --json`); `-` reads standard input. A
    /// shipped lesson's design in words (`uv-homing.design.toml`) is found by its name
    /// from any folder where no such file exists.
    #[arg(value_name = "FILE|-")]
    pub file: PathBuf,
    /// Sensor ranges and gait names from this experiment config.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// Runs `hexevo encode`.
pub fn run(a: EncodeArgs) -> Result<()> {
    let cfg = load_config(a.config.as_deref())?;
    let (text, origin) = if a.file.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| Error::input(format!("standard input: {e}")))?;
        (s, "<stdin>".to_string())
    } else {
        match std::fs::read_to_string(&a.file) {
            Ok(s) => (s, a.file.display().to_string()),
            // A shipped lesson's design in words, by its name, from any folder (the
            // lessons' `made_by` recipes), where no such file is on disk.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                match crate::experiment::lessons::shipped_design_source(&a.file) {
                    Some((name, text)) => (text.to_string(), format!("{name} (shipped)")),
                    None => {
                        return Err(Error::input(format!(
                            "{}: cannot read design file: {e}",
                            a.file.display()
                        )))
                    }
                }
            }
            Err(e) => {
                return Err(Error::input(format!(
                    "{}: cannot read design file: {e}",
                    a.file.display()
                )))
            }
        }
    };
    let c = encode_text(&text, &origin, &cfg)?;
    outln!("{c}");
    Ok(())
}
