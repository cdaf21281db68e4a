"""The paper's perceptual study (Table 2) as a kit: the statistics of its answers (``stats``)."""
