// Sharp corners for detected boundaries: a pixel's chord cuts straight across a corner that
// lies inside it, and the chords of a needle's tip stop short of it (it came out 2 px short).
// A corner between two straight arms is put back where the arms, continued, cross.
#pragma once

#include <functional>

#include "bixels/polyline.hpp"

namespace bixels::corners {

inline constexpr double kMinArm = 2.0;     // px of path: a straight arm this long
inline constexpr double kStraight = 0.05;  // px: its points this near one line (a disc of radius 10 bends 0.05 over 2 px)
inline constexpr double kMaxReach = 5.0;   // px from a straight arm's end to where it meets another

// Whether the count points all lie within kStraight of the line through the first and the
// last (false where those coincide).
bool straight(const Point* points, std::size_t count);

// Where two arms ending at a and b, running on along the unit directions u and w, cross:
// ahead of both within `reach` (or at most `behind` back from either end). False if not.
bool crossing(Point a, Point u, Point b, Point w, double reach, Point& at, double behind = 0);
// Whether arms running on along u and w make a corner: 30 degrees or more from straight on.
bool turns(Point u, Point w);

// Whether the pixels take a corner: given the same stretch of boundary as it is (the cut)
// and with the cut replaced by the crossing, sharp[corner] (sharp), each with the arms' two
// points either side of it. It may move the corner to where the pixels put it.
using Judge = std::function<bool(const Point* cut, int cut_count, Point* sharp, int sharp_count, int corner)>;

// Replaces each short cut (at most 3.5 px of path) between two straight arms (as above)
// that turn with their crossing, where `judge` agrees (a rounded corner has such a cut
// too), at the place it gives. The line's ends stay (junctions share them); a closed line
// (front == back) is taken round.
void sharpen(Polyline& line, const Judge& judge);

}  // namespace bixels::corners
