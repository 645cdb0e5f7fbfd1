% differential test: arith compare

%? 1 < 2
%? 2 =< 2.0
%? 3 > 4
%? 1 =:= 1.0
%? 1 =\= 2
%? 1.5 >= 1
%? X = 3, X * 2 =:= 6
%? a < 1
%? X < 1
