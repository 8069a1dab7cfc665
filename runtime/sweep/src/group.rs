//! One diagnostic per distinct problem, however many cases share it: a
//! base file with a bad value fails all 10 000 cases the same way, and
//! the user needs to read it once, with how many cases and which.

use std::collections::HashMap;
use vehron_config::{Diagnostic, Severity};

/// Most distinct problems listed; the rest are counted.
pub const MAX_GROUPS: usize = 50;
/// Case ids named per problem.
const IDS_SHOWN: usize = 5;

type Key = (bool, String, Option<(u32, u32)>, String, String, Option<String>);

struct Group {
    diagnostic: Diagnostic,
    cases: u64,
    last_case: u64,
    first: Vec<u64>,
}

#[derive(Default)]
pub struct Groups {
    index: HashMap<Key, usize>,
    groups: Vec<Group>,
}

impl Groups {
    pub fn add(&mut self, d: &Diagnostic, case: u64) {
        let key = (d.severity == Severity::Error, d.file.clone(), d.pos.map(|p| (p.line, p.col)), d.yaml_path.clone(), d.message.clone(), d.hint.clone());
        let at = *self.index.entry(key).or_insert_with(|| {
            self.groups.push(Group { diagnostic: d.clone(), cases: 0, last_case: u64::MAX, first: Vec::new() });
            self.groups.len() - 1
        });
        let g = &mut self.groups[at];
        // The same finding twice in one case counts once.
        if g.last_case != case {
            g.cases += 1;
            g.last_case = case;
            if g.first.len() < IDS_SHOWN {
                g.first.push(case);
            }
        }
    }

    pub fn has_errors(&self) -> bool {
        self.groups.iter().any(|g| g.diagnostic.severity == Severity::Error)
    }

    /// The problems in the order first met, each saying which of `total`
    /// cases have it (nothing when the sweep is one case).
    pub fn finish(self, total: u64, id: &dyn Fn(u64) -> String) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        let mut hidden = [0usize; 2];
        for g in self.groups {
            let error = g.diagnostic.severity == Severity::Error;
            let shown = out.iter().filter(|d: &&Diagnostic| d.severity == g.diagnostic.severity).count();
            if shown >= MAX_GROUPS {
                hidden[usize::from(error)] += 1;
                continue;
            }
            let mut d = g.diagnostic;
            if total > 1 {
                d.message = format!("{} ({})", d.message, which(g.cases, total, &g.first, id));
            }
            out.push(d);
        }
        for (error, n) in [(false, hidden[0]), (true, hidden[1])].into_iter().filter(|(_, n)| *n > 0) {
            let what = if error { "errors" } else { "warnings" };
            let severity = if error { Severity::Error } else { Severity::Warning };
            out.push(Diagnostic {
                severity,
                file: String::new(),
                pos: None,
                yaml_path: String::new(),
                message: format!("{n} further distinct {what} are not shown (the first {MAX_GROUPS} are above)"),
                hint: None,
            });
        }
        out
    }
}

fn which(cases: u64, total: u64, first: &[u64], id: &dyn Fn(u64) -> String) -> String {
    if cases == total {
        return format!("in all {total} cases");
    }
    let mut ids: Vec<String> = first.iter().map(|&c| id(c)).collect();
    if cases > first.len() as u64 {
        ids.push("…".into());
    }
    format!("in {cases} of {total} cases: {}", ids.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_config::ConfigError;

    fn diag(message: &str) -> Diagnostic {
        ConfigError::single("s.yaml", None, "sweep.parameters.x", message, None).diagnostics.remove(0)
    }

    #[test]
    fn shared_findings_become_one_line_with_the_cases_that_have_them() {
        let mut g = Groups::default();
        for case in 0..100 {
            g.add(&diag("everywhere"), case);
            g.add(&diag("everywhere"), case);
            if case % 10 == 3 {
                g.add(&diag("some"), case);
            }
        }
        g.add(&diag("once"), 42);
        let out = g.finish(100, &|c| format!("c{c:02}"));
        let text: Vec<String> = out.iter().map(|d| d.message.clone()).collect();
        assert_eq!(text, ["everywhere (in all 100 cases)", "some (in 10 of 100 cases: c03, c13, c23, c33, c43, …)", "once (in 1 of 100 cases: c42)"]);
    }

    #[test]
    fn past_the_limit_problems_are_counted_not_listed() {
        let mut g = Groups::default();
        for i in 0..(MAX_GROUPS + 3) {
            g.add(&diag(&format!("problem {i}")), 0);
        }
        let out = g.finish(1, &|c| c.to_string());
        assert_eq!(out.len(), MAX_GROUPS + 1);
        assert_eq!(out[0].message, "problem 0");
        assert_eq!(out[MAX_GROUPS].message, "3 further distinct errors are not shown (the first 50 are above)");
    }
}
