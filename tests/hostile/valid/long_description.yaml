# odd but valid: a long folded description
description: >
  line 0 of a long text that folds into one paragraph
  line 1 of a long text that folds into one paragraph
  line 2 of a long text that folds into one paragraph
  line 3 of a long text that folds into one paragraph
  line 4 of a long text that folds into one paragraph
  line 5 of a long text that folds into one paragraph
  line 6 of a long text that folds into one paragraph
  line 7 of a long text that folds into one paragraph
  line 8 of a long text that folds into one paragraph
  line 9 of a long text that folds into one paragraph
  line 10 of a long text that folds into one paragraph
  line 11 of a long text that folds into one paragraph
  line 12 of a long text that folds into one paragraph
  line 13 of a long text that folds into one paragraph
  line 14 of a long text that folds into one paragraph
  line 15 of a long text that folds into one paragraph
  line 16 of a long text that folds into one paragraph
  line 17 of a long text that folds into one paragraph
  line 18 of a long text that folds into one paragraph
  line 19 of a long text that folds into one paragraph
  line 20 of a long text that folds into one paragraph
  line 21 of a long text that folds into one paragraph
  line 22 of a long text that folds into one paragraph
  line 23 of a long text that folds into one paragraph
  line 24 of a long text that folds into one paragraph
  line 25 of a long text that folds into one paragraph
  line 26 of a long text that folds into one paragraph
  line 27 of a long text that folds into one paragraph
  line 28 of a long text that folds into one paragraph
  line 29 of a long text that folds into one paragraph
  line 30 of a long text that folds into one paragraph
  line 31 of a long text that folds into one paragraph
  line 32 of a long text that folds into one paragraph
  line 33 of a long text that folds into one paragraph
  line 34 of a long text that folds into one paragraph
parameters: {mu: 0.1, alpha: 15, K: 0.9}
