# odd but valid: trailing blanks and tabs
parameters: {mu: 0.1, alpha: 15, K: 0.9}   	
title: x	
