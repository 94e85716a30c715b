"""Language: the spaCy pipeline, sentence embeddings, instruction decomposition and answer parsing."""
