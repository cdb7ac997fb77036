//! What the trust suite measures of its reports: the label of the truth a recording was made
//! with, whether a report's most probable hypothesis is it, the reliability table of those
//! probabilities, and whether a report's verdict and sentence agree with its probabilities.
#![allow(dead_code)]

use hydrowave::diagnose::decision::rules::CLOSE_ODDS;
use hydrowave::emulator::Spec;
use hydrowave::model::params::parameter_info;
use serde_json::Value;

/// The hypothesis label of the truth: "none", effect names joined by '+', "stated:NAME" (with
/// "+effects" when there are effects too), or "other" for physics outside the vocabulary.
pub fn truth_label(spec: &Spec) -> String {
    let effects: Vec<&str> = spec.effects.iter().map(|e| e.name()).collect();
    if spec.outside_vocabulary() && effects.is_empty() {
        return "other".into();
    }
    if spec.outside_vocabulary() {
        // An effect beside physics outside the vocabulary: naming the effect (the rest still
        // missing) and `other` (something the vocabulary does not hold) are both true bets.
        return format!("{}|other", effects.join("+"));
    }
    match (effects.is_empty(), spec.wrong_stated) {
        (true, None) => "none".into(),
        (true, Some((i, _))) => format!("stated:{}", parameter_info(i).name),
        (false, Some((i, _))) => format!("stated:{}+{}", parameter_info(i).name, effects.join("+")),
        (false, None) => effects.join("+"),
    }
}

/// Whether two labels name the same hypothesis (effects in any order).
pub fn same_hypothesis(a: &str, b: &str) -> bool {
    let mut x: Vec<&str> = a.split('+').collect();
    let mut y: Vec<&str> = b.split('+').collect();
    x.sort_unstable();
    y.sort_unstable();
    x == y
}

/// One report's bet: its most probable hypothesis, that probability, and whether it is right.
#[derive(Clone, Debug)]
pub struct Bet {
    pub report: String,
    pub winner: String,
    pub probability: f64,
    pub right: bool,
}

/// The most probable hypothesis of a report.json.
pub fn leader(report: &Value) -> (String, f64) {
    report["probabilities"]
        .as_object()
        .into_iter()
        .flatten()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(0.0)))
        .fold((String::new(), -1.0), |a, b| if b.1 > a.1 { b } else { a })
}

/// `truth`: a label, or labels that are each a true bet, joined by `|`.
pub fn bet(name: &str, report: &Value, truth: &str) -> Bet {
    let (winner, probability) = leader(report);
    Bet {
        report: name.to_string(),
        right: truth.split('|').any(|t| same_hypothesis(&winner, t)),
        winner,
        probability,
    }
}

/// A bin of the reliability table.
#[derive(Clone, Debug)]
pub struct Bin {
    pub lo: f64,
    pub hi: f64,
    pub reports: usize,
    pub mean_probability: f64,
    pub share_right: f64,
}

pub const BIN_EDGES: [f64; 7] = [0.0, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0 + 1e-9];

/// The bets binned by the winner's stated probability.
pub fn reliability(bets: &[Bet]) -> Vec<Bin> {
    BIN_EDGES
        .windows(2)
        .map(|w| {
            let inside: Vec<&Bet> = bets
                .iter()
                .filter(|b| b.probability >= w[0] && b.probability < w[1])
                .collect();
            let n = inside.len().max(1) as f64;
            Bin {
                lo: w[0],
                hi: w[1].min(1.0),
                reports: inside.len(),
                mean_probability: inside.iter().map(|b| b.probability).sum::<f64>() / n,
                share_right: inside.iter().filter(|b| b.right).count() as f64 / n,
            }
        })
        .collect()
}

/// Why a report's verdict or sentence contradicts its probabilities, if it does: checked from
/// the report alone, by the definitions of measurement.md ("Version 3").
pub fn contradiction(report: &Value) -> Option<String> {
    let mut p: Vec<(String, f64)> = report["probabilities"]
        .as_object()?
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(0.0)))
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (lead, p_lead) = p.first()?.clone();
    let close: Vec<&(String, f64)> = p[1..]
        .iter()
        .filter(|(_, q)| *q > 0.0 && q * CLOSE_ODDS >= p_lead)
        .collect();
    let sum: f64 = p.iter().map(|x| x.1).sum();
    let verdict = report["verdict"].as_str()?;
    let reason = report["reason"].as_str().unwrap_or("");
    let named: Vec<&str> = report["named_effects"]
        .as_array()?
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    let is_effects = |l: &str| l != "none" && l != "other" && !l.starts_with("stated:");
    let wrong = |why: &str| Some(format!("{verdict} but {why} (leader {lead} {p_lead:.3})"));
    if (sum - 1.0).abs() > 1e-6 {
        return wrong(&format!("the probabilities sum to {sum}"));
    }
    match verdict {
        "named" if !is_effects(&lead) => wrong("the leader is not effects of the vocabulary"),
        "named" if !close.is_empty() => wrong(&format!("{} is close", close[0].0)),
        "named" if !same_hypothesis(&lead, &named.join("+")) => wrong(&format!("named {named:?}")),
        "named" | "ambiguous" if !reason.contains(lead.as_str()) => {
            wrong("the sentence does not name the leader")
        }
        "ambiguous" if !is_effects(&lead) || close.is_empty() => {
            wrong("there are not two close hypotheses led by effects")
        }
        "unexplained" if lead != "other" && !lead.starts_with("stated:") => {
            wrong("neither other nor a stated value leads")
        }
        "none" if lead != "none" => wrong("none does not lead"),
        "none" if close.iter().any(|c| is_effects(&c.0)) => wrong("an effect is close"),
        "inconclusive" if !is_effects(&lead) && lead != "none" => {
            wrong("neither an effect nor none leads")
        }
        _ => None,
    }
}

/// A declared (uncertain) value the report does not account for, if there is one: each must be
/// calibrated, undetermined, or held at its stated value at a bound, and only one of those.
pub fn unaccounted(report: &Value, declared: &[&str]) -> Option<String> {
    let names_in = |field: &str| -> Vec<String> {
        report[field]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|v| v["name"].as_str().map(String::from))
            .collect()
    };
    let calibrated: Vec<String> = report["calibrated_parameters"]
        .as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    let (undetermined, held) = (
        names_in("undetermined_parameters"),
        names_in("declared_values_at_bound"),
    );
    declared.iter().find_map(|name| {
        let count = [&calibrated, &undetermined, &held]
            .iter()
            .filter(|list| list.iter().any(|n| n == name))
            .count();
        (count != 1).then(|| {
            format!(
                "declared value {name} is in {count} of calibrated, undetermined, held at a bound"
            )
        })
    })
}
