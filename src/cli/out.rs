//! The CLI's only ways to print, so that every command behaves alike when its reader goes
//! away, and usage errors in the one-line form the rest of the CLI uses.

use std::fmt;
use std::io::{ErrorKind, Write};

/// Writes to stdout. When the reader has gone (`hexevo simulate ... --json | head -c 10`
/// closes the pipe), the process ends at once with status 0 and no message, as `cat` or
/// `seq` do: there is nobody left to tell, and everything the command writes to files is
/// written before it prints. Any other write error (a full disk) is one line on stderr and
/// exit status 1.
pub fn stdout(args: fmt::Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args) {
        if e.kind() == ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        stderr(format_args!("error: cannot write to stdout: {e}\n"));
        std::process::exit(1);
    }
}

/// Writes to stderr, ignoring failures: progress and notes must not stop a run whose
/// stderr was closed (`hexevo evolve ... 2>&1 | head -1`).
pub fn stderr(args: fmt::Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// The subcommand path (`hexevo envs show`) that `args` (the process arguments, program
/// name first) name, as far as they name subcommands of `cmd`.
pub fn command_path(cmd: &clap::Command, args: &[String]) -> String {
    let mut path = vec![cmd.get_name().to_string()];
    let mut cur = cmd;
    for a in args.iter().skip(1) {
        match cur
            .get_subcommands()
            .find(|s| s.get_name() == a || s.get_all_aliases().any(|al| al == a))
        {
            Some(sub) => {
                path.push(sub.get_name().to_string());
                cur = sub;
            }
            None if a.starts_with('-') => continue,
            None => break,
        }
    }
    path.join(" ")
}

/// A clap usage error as one line: `hexevo: error: unexpected argument '--foo' found; see
/// 'hexevo evolve --help'`. clap's own rendering spans 5 or more lines (usage, blank lines,
/// the help hint); the README promises one line for bad input. The message keeps clap's
/// first paragraph (the error, with any indented continuation such as the missing argument
/// names or the possible values) and its tips.
pub fn usage_error_line(e: &clap::Error, command_path: &str) -> String {
    use clap::error::ErrorKind as K;
    let hint = format!("see '{command_path} --help'");
    if matches!(
        e.kind(),
        K::DisplayHelpOnMissingArgumentOrSubcommand | K::MissingSubcommand
    ) {
        return format!("hexevo: error: '{command_path}' needs a subcommand; {hint}");
    }
    let text = e.render().to_string();
    let mut paragraphs = text.split("\n\n");
    let mut parts: Vec<String> = Vec::new();
    if let Some(first) = paragraphs.next() {
        let joined: Vec<&str> = first
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        let msg = joined.join(" ");
        parts.push(msg.strip_prefix("error: ").unwrap_or(&msg).to_string());
    }
    for p in paragraphs {
        for l in p.lines().map(str::trim) {
            if l.starts_with("tip:") {
                parts.push(l.to_string());
            }
        }
    }
    parts.push(hint);
    format!("hexevo: error: {}", parts.join("; "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn line(args: &[&str]) -> String {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let e = crate::cli::Cli::try_parse_from(&args).expect_err("a usage error");
        usage_error_line(&e, &command_path(&crate::cli::Cli::command(), &args))
    }

    use clap::Parser;

    #[test]
    fn usage_errors_are_one_line_naming_the_subcommand() {
        let l = line(&["hexevo", "evolve", "--xyzzy"]);
        assert_eq!(
            l,
            "hexevo: error: unexpected argument '--xyzzy' found; see 'hexevo evolve --help'"
        );
        let l = line(&["hexevo", "envs", "show"]);
        assert!(
            l.contains("<NAME>") && l.ends_with("see 'hexevo envs show --help'"),
            "{l}"
        );
        let l = line(&["hexevo", "render", "--figure", "8", "--out", "a.png"]);
        assert!(l.contains("[possible values: 6, 7]"), "{l}");
        let l = line(&["hexevo", "envs"]);
        assert_eq!(
            l,
            "hexevo: error: 'hexevo envs' needs a subcommand; see 'hexevo envs --help'"
        );
        for l in [l, line(&["hexevo", "bogus"])] {
            assert!(!l.contains('\n'), "{l}");
        }
    }
}
