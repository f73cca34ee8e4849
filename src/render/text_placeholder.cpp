// replaced by the text layer
