% differential test: disjunction
color(red). color(green). color(blue).
warm(X) :- ( X = red ; X = orange ).

%? warm(X)
%? ( color(X) ; X = none )
%? ( X = 1 ; X = 2 ; X = 3 )
%? color(X), ( X = green ; X = blue )
%? warm(X), color(X)
%? ( fail ; true )
