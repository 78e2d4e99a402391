// Placeholder so ks_editor_ui has a source until code/ and chart/ add theirs.
