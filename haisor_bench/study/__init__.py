"""The paper's perceptual study (Table 2) as a kit: its protocol (``protocol``), the rating
sets, their key and the survey page (``make``, ``page/``), the participants' answers
(``answers``), Table 2 from them (``report``) and the statistics (``stats``)."""
