% differential test: length modes

%? length([a,b,c], N)
%? length(L, 2)
%? length([a|T], 3)
%? length(L, N), N >= 2, !
%? length([a,b], 3)
%? length(L, -1)
%? length(a, N)
