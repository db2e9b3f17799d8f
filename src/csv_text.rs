//! CSV text through the `csv` crate (RFC 4180): a field is quoted only where it needs it
//! (a comma, a quote or a line break in a train's or scenario's name). Numbers are
//! formatted by the caller, so every writer keeps its own digits.

/// The CSV text of `header` (comma-separated names, written as given) and `rows` of
/// formatted fields, each line ending in `\n`.
pub fn text<R, F>(header: &str, rows: R) -> String
where
    R: IntoIterator,
    R::Item: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    text_with(header, csv::QuoteStyle::Necessary, rows)
}

/// [`text`] with another quoting of the fields (`NonNumeric`: every field that is not a
/// number quoted, as the figures' long-format CSV has its labels).
pub fn text_with<R, F>(header: &str, quote: csv::QuoteStyle, rows: R) -> String
where
    R: IntoIterator,
    R::Item: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut writer = csv::WriterBuilder::new()
        .quote_style(quote)
        .flexible(true)
        .from_writer(format!("{header}\n").into_bytes());
    for row in rows {
        // Writing into memory fails only on unequal rows, which `flexible` allows.
        let _ = writer.write_record(row);
    }
    let bytes = writer.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_where_needed() {
        let text = text("a,b", [["1.50", "x"], ["", "say \"hi\", then"]]);
        assert_eq!(text, "a,b\n1.50,x\n,\"say \"\"hi\"\", then\"\n");
    }

    #[test]
    fn non_numeric_quotes_every_label() {
        let rows = [["MFM", "0.57", "NaN", ""]];
        let text = text_with("s,x,y,z", csv::QuoteStyle::NonNumeric, rows);
        assert_eq!(text, "s,x,y,z\n\"MFM\",0.57,NaN,\"\"\n");
    }
}
