% A clause head in a Prolog file must be callable.
X :- true.
"text" :- true.
p(X) :- q(X).
%~ error[E0301] 2:1 a clause head must be an atom or a compound term, not a variable
%~ error[E0301] 3:1 a clause head must be an atom or a compound term, not a string
